#!/usr/bin/env python3
"""mwd-web with many browsers and with hostile ones, against mwdd and
mwd-sim (rotating without end) over Modbus-RTU on a pty:

 10. 20 sessions at once: 2 Chromium pages, 17 python3-websockets clients
     and one raw socket that does the handshake by hand and then never
     reads (small SO_RCVBUF). The others keep receiving SURVEY at about
     survey_rate_hz throughout; the stalled one is dropped (/healthz
     browsers_dropped) and its socket closed by mwd-web; mwd-web holds one
     display-socket connection (mwdd's STATUS clients: it and our observer).
 11. Hostile WebSocket input: bytes that are not a frame, an unmasked
     frame, a binary frame, invalid UTF-8 and a message over
     max_message_bytes (each closes that connection, with the right close
     code); non-JSON text and bad commands (each answered with ERROR or
     COMMAND_RESULT ok:false, the connection staying open); a wrong Origin
     or Host at the handshake with commands on (HTTP 403). Afterwards
     mwd-web still serves the page and every other client keeps receiving."""
import argparse
import asyncio
import json
import os
import shutil
import socket
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from web_harness import (Checks, Client, Daemon, DEFAULT_SCALES, FrameReader, Observer, Sim, WebServer, health,  # noqa: E402
                         http_get, page_snapshot, say, skip_unless_browser, start_chromium, stop_all, wait_for,
                         workdir, ws_frame, ws_handshake)

RATE_HZ = 10.0
MAX_MESSAGE = 4096
CLIENTS = 17          # python3-websockets clients that read
PAGES = 2             # Chromium pages

MWDD_CONFIG = """
[field]
total_nt = 50000.0
dip_deg = 60.0
[display]
socket = "{socket}"
[state]
directory = "{state}"
""" + DEFAULT_SCALES

WEB_CONFIG = f"""
max_browsers = 32
max_message_bytes = {MAX_MESSAGE}
browser_buffer_bytes = 65536   # the least allowed: a browser that stops reading goes soon
write_stall_s = 2.0
survey_rate_hz = {RATE_HZ}
[display]
socket = "{{socket}}"
[page]
table_rows = 10                # the fewest allowed, so that the least buffer holds the table
[commands]
enabled = true
token_file = "{{token}}"
"""


class WsClients:
    """python3-websockets clients on an event loop of their own: each keeps the arrival time of every SURVEY."""

    def __init__(self, uri, origin, n):
        import websockets
        self.websockets = websockets
        self.uri, self.origin = uri, origin
        self.times = [[] for _ in range(n)]
        self.errors = [None] * n
        self.socks = [None] * n
        self.loop = asyncio.new_event_loop()
        self.thread = threading.Thread(target=self.loop.run_forever, daemon=True)
        self.thread.start()
        self.futures = [asyncio.run_coroutine_threadsafe(self._client(i), self.loop) for i in range(n)]

    async def _client(self, i):
        try:
            async with self.websockets.connect(self.uri, origin=self.origin, open_timeout=30, max_size=1 << 20,
                                               ping_interval=None) as ws:
                self.socks[i] = ws
                async for msg in ws:
                    if '"class":"SURVEY"' in msg[:20] and json.loads(msg).get("valid"):
                        self.times[i].append(time.time())
        except self.websockets.exceptions.ConnectionClosedOK:
            pass
        except Exception as e:  # noqa: BLE001 - reported by the test
            self.errors[i] = repr(e)

    def connected(self):
        return sum(1 for s in self.socks if s is not None and s.open)

    def stop(self):
        async def close_all():
            await asyncio.gather(*(s.close() for s in self.socks if s is not None), return_exceptions=True)
        try:
            asyncio.run_coroutine_threadsafe(close_all(), self.loop).result(15)
        except Exception as e:  # noqa: BLE001
            print(f"   closing the clients: {e}")
        for f in self.futures:
            try:
                f.result(10)
            except Exception:  # noqa: BLE001
                pass
        self.loop.call_soon_threadsafe(self.loop.stop)
        self.thread.join(5)


def rate_report(times, t0, t1, bin_s=4.0):
    """(rate over [t0, t1], the least count in a bin of bin_s, the longest gap, s)."""
    ts = [x for x in times if t0 <= x <= t1]
    rate = len(ts) / (t1 - t0)
    bins = []
    b = t0
    while b + bin_s <= t1 + 1e-9:
        bins.append(sum(1 for x in ts if b <= x < b + bin_s))
        b += bin_s
    edges = [t0] + ts + [t1]
    gap = max(edges[i + 1] - edges[i] for i in range(len(edges) - 1))
    return rate, min(bins) if bins else 0, gap


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwd-web", required=True)
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwd-sim", required=True)
    args = ap.parse_args()
    skip_unless_browser()
    t = Checks()
    wd = workdir("mwd-web-sessions-")
    token = os.urandom(24).hex()
    token_file = os.path.join(wd, "token")
    fd = os.open(token_file, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    os.write(fd, (token + "\n").encode())
    os.close(fd)

    driver = sim = d = web = obs = clients = stalled = None
    try:
        say("starting Chromium")
        driver = start_chromium()
        sim = Sim(args.mwd_sim, wd, ["--scenario", "demo", "--rpm", "20"]).start()
        d = Daemon(args.mwdd, wd, sim.mwdd_link_config() + MWDD_CONFIG).start()
        obs = Observer(d.socket)
        # What mwdd sends a client that asks what mwd-web asks ({"cmd":"watch","rate_hz":10}).
        probe = Client(d.socket)
        probe.send(json.dumps({"cmd": "watch", "rate_hz": RATE_HZ}) + "\n")
        probe.first("SURVEY", 10)
        t_probe = time.time()
        upstream_rate = sum(1 for o in probe.lines(3.0) if o.get("class") == "SURVEY") / (time.time() - t_probe)
        probe.close()
        say(f"mwdd sends {upstream_rate:.1f} SURVEY a second to a client watching at {RATE_HZ:g} Hz")
        web = WebServer(args.mwd_web, wd, WEB_CONFIG.format(socket=d.socket, token=token_file)).start()
        port = web.port
        origin = web.origin
        status, _, page_body = http_get(port, "/")
        t.check("mwd-web serves the page", status == 200 and b"/app.js" in page_body, str(status))

        # ----------------------------------------------------------- 20 sessions
        handles = []
        for i in range(PAGES):
            if i:
                driver.switch_to.new_window("window")
            driver.get(origin + "/")
            handles.append(driver.current_window_handle)
        for h in handles:
            driver.switch_to.window(h)
            ok = wait_for(lambda: page_snapshot(driver)["conn"] == "connected", 30)
            driver.execute_script("""
              window.__updates = [];
              new MutationObserver(() => window.__updates.push(Date.now()))
                .observe(document.getElementById('tf-pointer'), {attributes: true, attributeFilter: ['data-angle']});
            """)
            t.check(f"Chromium page {handles.index(h) + 1} connects", ok is not None)
        clients = WsClients(f"ws://127.0.0.1:{port}/ws", origin, CLIENTS)
        t.check(f"{CLIENTS} python3-websockets clients connect", wait_for(lambda: clients.connected() == CLIENTS, 30),
                f"{clients.connected()} connected; errors {[e for e in clients.errors if e][:2]}")
        stalled, st, head, _ = ws_handshake(port, origin=origin, rcvbuf=2048)
        t.check("the raw client's hand-made handshake is accepted (101)", st == 101, head.splitlines()[0] if head else "")
        t_start = time.time()
        h0 = wait_for(lambda: (lambda h: h if h["browsers"] == CLIENTS + PAGES + 1 else None)(health(port)), 10)
        t.check("mwd-web has 20 browsers", h0 is not None, str(health(port)))
        say("20 sessions connected; the raw one reads nothing from now on")

        dropped = wait_for(lambda: health(port)["browsers_dropped"] >= 1, 45, 0.25)
        t_drop = time.time()
        say(f"the stalled client was dropped {t_drop - t_start:.1f} s after it stopped reading" if dropped else
            "the stalled client was not dropped")
        t.check("the client that stops reading is dropped (browsers_dropped)", dropped is not None, str(health(port)))
        h1 = health(port)
        t.check("only that one", h1["browsers_dropped"] == 1 and h1["browsers"] == CLIENTS + PAGES, str(h1))
        # Its socket: what was queued, then the end of the stream.
        end = None
        stalled.settimeout(10)
        got = 0
        try:
            while True:
                chunk = stalled.recv(65536)
                if not chunk:
                    end = "eof"
                    break
                got += len(chunk)
        except ConnectionResetError:
            end = "reset"
        except socket.timeout:
            end = None
        t.check("and its socket is closed by mwd-web", end in ("eof", "reset"), f"{end} after {got} bytes")
        say(f"the stalled socket: {got} bytes queued, then {end}")
        time.sleep(4.0)  # the others, after the drop
        t_end = time.time()

        slow = []
        for i, ts in enumerate(clients.times):
            rate, least, gap = rate_report(ts, t_start, t_end)
            # "About survey_rate_hz": mwdd sends mwd-web SURVEY at that rate (its watch command), so a
            # browser that reads should get nearly all of them; never more. What mwdd itself sends is the
            # measure (measured above): on a loaded machine (the sanitizer build beside Chromium) a
            # simulated tool polled over a pty can fall below the rate, and that is not mwd-web's doing.
            sent = min(RATE_HZ, upstream_rate)
            if not (rate >= 0.8 * sent and rate <= RATE_HZ * 1.1 + 0.2 and least >= 0.4 * sent * 4 and gap <= 3.0):
                slow.append(f"client {i}: {rate:.1f}/s, least {least} in 4 s, gap {gap:.2f} s")
        rates = [rate_report(ts, t_start, t_end)[0] for ts in clients.times]
        say(f"websockets clients: SURVEY {min(rates):.1f} to {max(rates):.1f} a second over {t_end - t_start:.0f} s")
        t.check(f"every websockets client got SURVEY at about {RATE_HZ:g} Hz throughout (at most that)", not slow,
                f"mwdd sent mwd-web {upstream_rate:.1f}/s; " + "; ".join(slow[:4]))
        t.check("none of them was closed", not [e for e in clients.errors if e] and clients.connected() == CLIENTS,
                str([e for e in clients.errors if e][:2]))
        for n, h in enumerate(handles, 1):
            driver.switch_to.window(h)
            upd = [x / 1000.0 for x in driver.execute_script("return window.__updates")]
            rate, least, gap = rate_report(upd, t_start, t_end)
            say(f"page {n}: {rate:.1f} pointer updates a second, longest gap {gap:.2f} s")
            t.check(f"Chromium page {n} kept updating throughout", rate >= 0.5 * RATE_HZ and gap <= 3.0,
                    f"{rate:.1f}/s, gap {gap:.2f} s")
        statuses = [o for tt, o in obs.of("STATUS", since=t_start + 1.5) if tt <= t_end]
        t.check("mwd-web holds one display-socket connection (mwdd's STATUS clients = 2, with our observer)",
                statuses and all(o["clients"] == 2 for o in statuses), str([o["clients"] for o in statuses]))

        # ---------------------------------------------------------- 11: hostile
        bad_before = health(port)["bad_messages"]

        def hostile(name, data, want_codes):
            s, st, _, rest = ws_handshake(port, origin=origin)
            r = FrameReader(s, rest)
            for _ in r.messages(0.5):
                pass
            s.sendall(data)
            how, code = r.closed_by_server(10)
            s.close()
            t.check(f"{name}: mwd-web closes that connection ({'/'.join(map(str, want_codes))})",
                    st == 101 and how == "close" and code in want_codes, f"{st} {how} {code}")

        hostile("bytes that are not a WebSocket frame", b"\x00\xffGET / HTTP/1.1 this is not a frame\r\n\r\n" * 4,
                (1002,))
        hostile("an unmasked client frame", ws_frame('{"cmd":"survey","id":1}', mask=False), (1002,))
        hostile("a binary frame", ws_frame(b"\x01\x02\x03", opcode=2), (1003,))
        hostile("a text frame that is not UTF-8", ws_frame(b'{"cmd":"\xff\xfe"}'), (1007,))
        hostile(f"a message of {MAX_MESSAGE + 1} bytes (over max_message_bytes)",
                ws_frame('"' + "x" * (MAX_MESSAGE - 1) + '"'), (1009,))
        hostile(f"a message of {MAX_MESSAGE + 1} bytes in fragments",
                ws_frame("x" * 3000, fin=False) + ws_frame("y" * (MAX_MESSAGE + 1 - 3000), opcode=0), (1009,))

        # Non-JSON text and bad commands: each answered, the connection stays.
        bad = ["hello", "[1,2]", "{}", "null", '{"cmd":42}', '{"cmd":"reboot","id":1}', '{"cmd":"survey","id":"x"}',
               '{"cmd":"survey","id":1.5}',
               json.dumps({"cmd": "survey", "id": 2, "md_m": -4, "token": token}),
               json.dumps({"cmd": "survey", "id": 3, "force": "yes", "token": token}),
               json.dumps({"cmd": "survey", "id": 4, "token": token, "reboot": True}),
               json.dumps({"cmd": "calibrate", "id": 5, "token": token}),
               json.dumps({"cmd": "calibrate", "id": 6, "reference_azimuth_deg": 400, "token": token}),
               json.dumps({"cmd": "survey", "id": 7, "token": 12345}),
               "[" * 1500 + "]" * 1500,
               '{"cmd":"survey","id":8,"md_m":1e999}',
               "x" * MAX_MESSAGE]  # exactly max_message_bytes: answered, not closed
        refused = {20: json.dumps({"cmd": "survey", "id": 20}),                                # no token
                   21: json.dumps({"cmd": "survey", "id": 21, "token": "not-" + token}),       # wrong token
                   22: json.dumps({"cmd": "survey", "id": 22, "token": token})}                # mwdd: moving
        s, st, _, rest = ws_handshake(port, origin=origin)
        r = FrameReader(s, rest)
        for _ in r.messages(0.5):
            pass
        for m in bad + list(refused.values()):
            s.sendall(ws_frame(m))
        errors, results, surveys, ends = [], {}, 0, []
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline and not (len(errors) >= len(bad) and len(results) >= len(refused) and
                                                   surveys >= 10):
            for o in r.messages(1.0):
                if isinstance(o, tuple):
                    ends.append(o)
                    break
                if o.get("class") == "ERROR":
                    errors.append(o.get("message"))
                elif o.get("class") == "COMMAND_RESULT":
                    results[o.get("id")] = o
                elif o.get("class") == "SURVEY" and len(errors) >= len(bad):
                    surveys += 1
            if ends:
                break
        t.check(f"{len(bad)} non-JSON texts and bad commands: {len(bad)} ERROR replies",
                len(errors) == len(bad), f"{len(errors)}: {errors}")
        t.check("refused commands: COMMAND_RESULT ok:false (no token, wrong token, mwdd's refusal)",
                sorted(results) == sorted(refused) and all(o["ok"] is False for o in results.values()) and
                "token" in results.get(20, {}).get("error", "") and results.get(21, {}).get("error") == "wrong token"
                and "moving" in json.dumps(results.get(22, {}).get("reply")), json.dumps(results)[:600])
        t.check("and the connection stays open, receiving SURVEY", not ends and surveys >= 10, f"{ends} {surveys}")
        s.close()
        h2 = health(port)
        t.check("mwd-web counted the bad messages", h2["bad_messages"] - bad_before == len(bad), str(h2))

        # The handshake with a wrong Origin or Host, commands on.
        for name, host, org in (("a wrong Origin", None, "http://evil.example"),
                                ("Origin null", None, "null"),
                                ("an Origin of another port", None, f"http://127.0.0.1:{port + 1}"),
                                ("an Origin naming another host for this one", None, f"http://localhost:{port}"),
                                ("a wrong Host", f"evil.example:{port}", None),
                                ("a wrong Host with its own Origin", f"evil.example:{port}", f"http://evil.example:{port}"),
                                ("a Host with another port", f"127.0.0.1:{port + 1}", None)):
            s, st, head, _ = ws_handshake(port, host=host, origin=org)
            s.close()
            t.check(f"WebSocket handshake with {name}: HTTP 403", st == 403, head.splitlines()[0] if head else "")
        st, _, _ = http_get(port, "/", headers={"Host": f"evil.example:{port}"})
        t.check("the page with a wrong Host (DNS rebinding): HTTP 403", st == 403, str(st))
        s, st, head, _ = ws_handshake(port, host=f"localhost:{port}", origin=f"http://localhost:{port}")
        s.close()
        t.check("while localhost with its own Origin is accepted (101)", st == 101, head.splitlines()[0] if head else "")

        # ------------------------------------------------------------ afterwards
        t_after = time.time()
        time.sleep(4.0)
        t_after_end = time.time()
        st, _, body = http_get(port, "/")
        t.check("afterwards mwd-web still serves the page", st == 200 and body == page_body, str(st))
        t.check("and is running", web.alive() and health(port)["upstream"] == "connected", str(health(port)))
        slow = []
        for i, ts in enumerate(clients.times):
            rate, least, gap = rate_report(ts, t_after, t_after_end, bin_s=2.0)
            if rate < 0.5 * RATE_HZ or gap > 3.0:
                slow.append(f"client {i}: {rate:.1f}/s, gap {gap:.2f} s")
        t.check("and every websockets client keeps receiving", not slow and clients.connected() == CLIENTS,
                "; ".join(slow[:4]))
        for n, h in enumerate(handles, 1):
            driver.switch_to.window(h)
            upd = [x / 1000.0 for x in driver.execute_script("return window.__updates")]
            rate, _, gap = rate_report(upd, t_after, t_after_end, bin_s=2.0)
            snap = page_snapshot(driver)
            t.check(f"and Chromium page {n} keeps updating", rate >= 0.5 * RATE_HZ and snap["conn"] == "connected" and
                    snap["diagnostics_hidden"], f"{rate:.1f}/s, {snap['conn']}, {snap['diagnostics']}")
        last_status = obs.last("STATUS")
        t.check("still one display-socket connection from mwd-web", last_status and last_status[1]["clients"] == 2,
                str(last_status and last_status[1]["clients"]))
        logs = [e for e in driver.get_log("browser") if e.get("level") == "SEVERE"]
        t.check("no console errors in the pages", not logs, str(logs[:3]))
    finally:
        if stalled:
            stalled.close()
        stop_all(clients, driver, obs, web, d, sim)
    if t.failed:
        for name, p in (("mwd-web", os.path.join(wd, "mwd-web.log")), ("mwdd", os.path.join(wd, "mwdd.log"))):
            try:
                print(f"--- {name} log (last lines)\n" + "".join(open(p, errors="replace").readlines()[-25:]))
            except OSError:
                pass
    else:
        shutil.rmtree(wd, ignore_errors=True)
    t.finish()


if __name__ == "__main__":
    main()
