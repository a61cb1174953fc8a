#!/usr/bin/env python3
"""Three rigs on one broker, seen from the operations centre with
`mwdctl uplink-watch`: one mosquitto, three mwdd on the simulated link (each
in its own work directory: socket, state, log) and three mwd-uplink (rig-a,
rig-b, rig-c, each with its own well). Two or three forced station surveys
on each; then `mwdctl uplink-watch --once 2 --json` shows all three online
with the latest survey (log id and id) that each mwdd logged, and the plain
table names all three. The live view runs in tmux (130x30) as a person would
run it: the three rows are on the screen, and when one mwd-uplink is killed
with SIGKILL its row turns OFFLINE (the broker's last will) within seconds.
The panes are saved to uplink_three_rigs_tmux.txt in the working directory
(the build directory under ctest). mosquitto_sub checks the retained
`online` topics independently."""
import argparse
import json
import os
import signal
import subprocess
import time

from uplink_harness import (MWDD_CONFIG, Broker, Checks, Client, Daemon, Uplink, free_port, take_surveys,
                            uplink_config, wait_for, workdir)

RIGS = [("rig-a", "well-a1", 2), ("rig-b", "well-b7", 3), ("rig-c", "well-c2", 2)]


def log_tail(state):
    """(log_id, last survey id) of an mwdd survey log."""
    lines = open(os.path.join(state, "surveys.jsonl"), "rb").read().split(b"\n")[:-1]
    return json.loads(lines[0])["log_id"], max(json.loads(l)["id"] for l in lines[1:])


def retained(port, topic_filter, seconds=1.0):
    """{topic: payload} of the retained messages under topic_filter (mosquitto_sub)."""
    r = subprocess.run(["mosquitto_sub", "-h", "127.0.0.1", "-p", str(port), "-t", topic_filter, "-v",
                        "--retained-only", "-W", str(max(1, int(seconds)))], capture_output=True, timeout=seconds + 10)
    out = {}
    for line in r.stdout.decode(errors="replace").splitlines():
        if " " in line:
            topic, payload = line.split(" ", 1)
            out[topic] = payload
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwd-uplink", required=True)
    ap.add_argument("--mwdctl", required=True)
    args = ap.parse_args()
    t = Checks()
    started = time.time()
    wd = workdir("uplink-three-rigs-")
    broker = Broker(wd).start()
    addr = f"127.0.0.1:{broker.port}"
    tmux_sock = f"mwd-three-rigs-{os.getpid()}"
    tmux = ["tmux", "-L", tmux_sock]
    capture_file = os.path.abspath("uplink_three_rigs_tmux.txt")
    rigs = []
    try:
        for rig, well, n in RIGS:
            rwd = os.path.join(wd, rig)
            os.makedirs(rwd)
            d = Daemon(args.mwdd, rwd, MWDD_CONFIG).start()
            up = Uplink(args.mwd_uplink, rwd, uplink_config(d.socket, broker.port, rig=rig, well=well)).start()
            rigs.append({"rig": rig, "well": well, "n": n, "mwdd": d, "uplink": up})

        md = {"rig-a": 1000.0, "rig-b": 2000.0, "rig-c": 3000.0}
        for r in rigs:
            c = Client(r["mwdd"].socket)
            c.send('{"cmd":"watch","rate_hz":1}\n')
            r["ids"] = take_surveys(c, md[r["rig"]], r["n"])
            c.close()
            r["log_id"], r["last"] = log_tail(r["mwdd"].state)
            t.check(f"{r['rig']}: {r['n']} surveys logged by its mwdd (ids {r['ids']})",
                    len(r["ids"]) == r["n"] and r["last"] == r["ids"][-1], f"last in the log {r['last']}")
        for r in rigs:
            acked = wait_for(lambda: (c := r["uplink"].cursor()) and c["acked_id"] == r["last"], 15)
            t.check(f"{r['rig']}: mwd-uplink's cursor reached survey {r['last']}", acked, json.dumps(r["uplink"].cursor()))

        def latest_ids():
            got = retained(broker.port, "mwd/v1/+/+/survey/latest")
            return {json.loads(p)["rig"]: json.loads(p)["survey"]["id"] for p in got.values()}

        want = {r["rig"]: r["last"] for r in rigs}
        t.check("mosquitto_sub: survey/latest of each rig is its last survey",
                wait_for(lambda: latest_ids() == want, 10, step=0.3), f"{latest_ids()} != {want}")
        online = retained(broker.port, "mwd/v1/+/+/online")
        t.check("mosquitto_sub: the three retained online topics are true",
                online == {f"mwd/v1/{r['rig']}/{r['well']}/online": "true" for r in rigs}, str(online))

        # --once --json: one object per rig and well.
        t0 = time.time()
        p = subprocess.run([args.mwdctl, "uplink-watch", "--broker", addr, "--once", "2", "--json"],
                           capture_output=True, timeout=30)
        took = time.time() - t0
        t.check("uplink-watch --once 2 --json exits 0", p.returncode == 0, p.stderr.decode(errors="replace"))
        rows = {}
        for line in p.stdout.decode().splitlines():
            o = json.loads(line)
            rows[(o["rig"], o["well"])] = o
        print(f"  --once 2 --json took {took:.2f} s; stderr: {p.stderr.decode().strip()}", flush=True)
        t.check("one JSON object for each of the three rigs", sorted(rows) == sorted((r["rig"], r["well"]) for r in rigs),
                str(sorted(rows)))
        for r in rigs:
            o = rows.get((r["rig"], r["well"]), {})
            s = o.get("survey") or {}
            t.check(f"{r['rig']}: online, mwdd connected, latest survey {r['last']} of log {r['log_id'][:8]}",
                    o.get("online") is True and (o.get("link") or {}).get("mwdd") == "connected" and
                    s.get("id") == r["last"] and s.get("log_id") == r["log_id"] and o.get("malformed") == 0,
                    json.dumps(o))
            t.check(f"{r['rig']}: its survey's MD is the one asked for",
                    s.get("md_m") == md[r["rig"]] + r["n"] - 1, json.dumps(s))

        # The plain table.
        p = subprocess.run([args.mwdctl, "uplink-watch", "--broker", addr, "--once", "2"], capture_output=True,
                           timeout=30)
        table = p.stdout.decode()
        print(table, end="", flush=True)
        t.check("uplink-watch --once 2 exits 0", p.returncode == 0, p.stderr.decode(errors="replace"))
        lines = table.splitlines()
        for r in rigs:
            row = [l for l in lines if l.startswith(f"{r['rig']}/{r['well']} ")]
            t.check(f"the table has {r['rig']}'s row, online, with survey #{r['last']}",
                    len(row) == 1 and " online " in row[0] and f" #{r['last']} " in row[0], table)
        t.check("the table fits in 120 columns", all(len(l) <= 120 for l in lines), str(max(map(len, lines))))

        # A broker that is not there: exit 1 with a clear message.
        dead = free_port()
        p = subprocess.run([args.mwdctl, "uplink-watch", "--broker", f"127.0.0.1:{dead}", "--once", "1"],
                           capture_output=True, timeout=30)
        msg = p.stderr.decode(errors="replace").strip()
        t.check("no broker: exit 1, 'cannot connect ... Connection refused'",
                p.returncode == 1 and "cannot connect to the MQTT broker" in msg and "refused" in msg.lower(), msg)
        print(f"  no broker: {msg}", flush=True)

        # The live view in tmux, as a person runs it.
        subprocess.run(tmux + ["new-session", "-d", "-s", "watch", "-x", "130", "-y", "30",
                               f"exec {args.mwdctl} uplink-watch --broker {addr}"], check=True,
                       env={**os.environ, "TERM": os.environ.get("TERM") or "xterm"})

        def pane():
            r = subprocess.run(tmux + ["capture-pane", "-p", "-t", "watch"], capture_output=True, timeout=10)
            return r.stdout.decode(errors="replace")

        def row_of(screen, r):
            return next((l for l in screen.splitlines() if l.startswith(f"{r['rig']}/{r['well']} ")), "")

        def all_online(screen):
            return all(" online " in row_of(screen, r) for r in rigs) and "connected since" in screen

        screen = wait_for(lambda: (s := pane()) and all_online(s) and s, 8, step=0.3) or pane()
        with open(capture_file, "w") as f:
            f.write("== live view, three rigs up ==\n" + screen)
        t.check("tmux: the three rows are on the screen, online, and the broker connected", all_online(screen), screen)
        t.check("tmux: each row shows its latest survey",
                all(f" #{r['last']} " in row_of(screen, r) for r in rigs), screen)

        victim = rigs[1]
        killed_at = time.time()
        victim["uplink"].stop(signal.SIGKILL)

        def offline_seen():
            s = pane()
            ok = " OFFLINE " in row_of(s, victim) and all(" online " in row_of(s, r) for r in rigs if r is not victim)
            return s if ok else None

        screen2 = wait_for(offline_seen, 6, step=0.2)
        after = time.time() - killed_at
        screen2 = screen2 or pane()
        with open(capture_file, "a") as f:
            f.write(f"\n== {after:.1f} s after SIGKILL of {victim['rig']}'s mwd-uplink ==\n" + screen2)
        t.check(f"tmux: {victim['rig']}'s row turned OFFLINE ({after:.1f} s after the SIGKILL), the others online",
                " OFFLINE " in row_of(screen2, victim) and after < 6, screen2)
        print(f"  panes saved to {capture_file}", flush=True)
        online = retained(broker.port, "mwd/v1/+/+/online")
        t.check("mosquitto_sub: the killed rig's online is false (last will), the others true",
                online == {f"mwd/v1/{r['rig']}/{r['well']}/online": ("false" if r is victim else "true") for r in rigs},
                str(online))
        alive = subprocess.run(tmux + ["has-session", "-t", "watch"], capture_output=True).returncode == 0
        t.check("the live view is still running", alive)
    finally:
        subprocess.run(tmux + ["kill-server"], capture_output=True)
        for r in rigs:
            r["uplink"].stop()
            r["mwdd"].stop()
        broker.stop()
    print(f"  {time.time() - started:.1f} s for the run", flush=True)
    t.finish()


if __name__ == "__main__":
    main()
