#!/usr/bin/env python3
"""mwdd's display socket under awkward clients: one that never reads, 50 at
once, malformed commands, a disconnect mid-line. Processing and the other
clients carry on, and the counters say so. Uses the in-process simulated tool
so that it needs no link."""
import argparse
import socket
import subprocess
import time

from mwdd_harness import Checks, Client, Daemon, DEFAULT_SCALES, workdir

CONFIG = """
[link]
kind = "sim"
[sim]
scenario = "demo"
rate_hz = 2000
[display]
socket = "{socket}"
mode = "0600"
client_buffer_bytes = 1048576
max_clients = 80
[state]
directory = "{state}"
""" + DEFAULT_SCALES


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    args = ap.parse_args()
    t = Checks()
    d = Daemon(args.mwdd, workdir("mwdd-clients-"), CONFIG).start()
    try:
        # A client that connects and never reads.
        stuck = socket.socket(socket.AF_UNIX)
        stuck.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        stuck.connect(d.socket)
        reader = Client(d.socket)
        first = reader.first("STATUS", 5)
        t.check("greeting has VERSION then STATUS", first is not None)
        seqs = [o["seq"] for o in reader.lines(3.0) if o.get("class") == "SURVEY"]
        t.check("a reading client keeps getting every frame while another is stuck",
                len(seqs) > 3000 and all(b == a + 1 for a, b in zip(seqs, seqs[1:])),
                f"{len(seqs)} frames")
        # From here on the reader asks for fewer frames: a Python loop on a
        # busy machine should not risk being the slow client itself.
        reader.send('{"cmd":"watch","rate_hz":50}\n{"cmd":"status"}\n')
        st = reader.first("STATUS", 8, pred=lambda o: o.get("clients_dropped", 0) >= 1)
        t.check("the stuck client was dropped and counted", st is not None and st["clients_dropped"] >= 1,
                str(st and st.get("clients_dropped")))
        t.check("no ring drops meanwhile", st is not None and st["ring_drops"] == 0)

        # Malformed commands: an ERROR line each, and the connection carries on.
        reader.send("this is not json\n")
        err = reader.first("ERROR", 3)
        t.check("malformed command gets an ERROR line", err is not None and err.get("message") == "bad command")
        reader.send('{"cmd":"reboot"}\n{"cmd":"watch","rate_hz":"x"}\n' + "x" * 10000 + "\n")
        errors = sum(1 for o in reader.lines(2.0) if o.get("class") == "ERROR")
        t.check("each bad command (unknown, wrong type, over-long) gets an ERROR", errors >= 3, str(errors))
        reader.send('{"cmd":"watch","rate_hz":10,"unknown_key":true}\n')
        w = reader.first("WATCH", 3)
        t.check("unknown keys are ignored", w is not None and w["rate_hz"] == 10)
        n = sum(1 for o in reader.lines(2.0) if o.get("class") == "SURVEY")
        t.check("watch rate_hz throttles SURVEY to about 10 per second", 12 <= n <= 24, str(n))
        reader.send('{"cmd":"status"}\n')
        st = reader.first("STATUS", 3)
        t.check("bad commands are counted", st is not None and st["bad_commands"] >= 4, str(st and st["bad_commands"]))

        # A client that disconnects mid-line.
        half = socket.socket(socket.AF_UNIX)
        half.connect(d.socket)
        half.sendall(b'{"cmd":"sta')
        half.close()

        # 50 clients at once, one of them socat (an independent peer).
        clients = [Client(d.socket) for _ in range(49)]
        greeting = clients[-1].first("STATUS", 5)
        t.check("status counts the clients (the 50th sees 50)", greeting is not None and greeting["clients"] >= 50,
                str(greeting and greeting["clients"]))
        socat = subprocess.Popen(["socat", "-u", f"UNIX-CONNECT:{d.socket}", "-"], stdout=subprocess.PIPE)
        got = [c.first("SURVEY", 5) is not None for c in clients]
        t.check("50 clients at once all get SURVEY lines", all(got), f"{sum(got)}/49 + socat")
        time.sleep(1.0)
        socat.terminate()
        out = socat.communicate()[0]
        t.check("socat as a peer reads VERSION and SURVEY", b'"class":"VERSION"' in out and b'"class":"SURVEY"' in out)
        reader.send('{"cmd":"status"}\n')
        st = reader.first("STATUS", 3)
        for c in clients:
            c.close()
        t.check("the daemon is still running", d.alive())
        statuses = [o["frames"] for o in reader.lines(2.5) if o.get("class") == "STATUS"]
        t.check("processing carried on throughout (STATUS frame count keeps rising)",
                len(statuses) >= 2 and statuses[-1] - statuses[0] >= 1000, str(statuses))
        stuck.close()
    finally:
        rc = d.stop()
    t.check("SIGTERM stops cleanly (exit 0)", rc == 0, str(rc))
    import os
    t.check("the socket file is removed on stop", not os.path.exists(d.socket))
    t.finish()


if __name__ == "__main__":
    main()
