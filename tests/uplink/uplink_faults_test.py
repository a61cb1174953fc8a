#!/usr/bin/env python3
"""Store-and-forward through faults: 500 station surveys are driven through
mwdd while the broker (Debian's mosquitto, persistence on) is restarted 5
times with SIGTERM, mwd-uplink is killed with SIGKILL twice and mwdd once.
The independent subscriber (mosquitto_sub, QoS 1, persistent session)
receives every survey of mwdd's log, byte for byte as logged, in id order
once duplicates (same log id and survey id) are removed; the duplicates are
counted and printed. The cursor ends at the last survey, and `online` went
false by the last will after each SIGKILL."""
import argparse
import json
import os
import signal
import threading
import time
import zlib

from uplink_harness import (MWDD_CONFIG, Broker, Checks, Client, Daemon, Subscriber, Uplink, uplink_config,
                            wait_for, workdir)

TOTAL = 500


def crc_ok(record_bytes):
    raw = record_bytes
    at = raw.rindex(b'"crc32":')
    return json.loads(raw)["crc32"] == "%08x" % zlib.crc32(raw[:at])


def log_records(state):
    lines = open(os.path.join(state, "surveys.jsonl"), "rb").read().split(b"\n")[:-1]
    header = json.loads(lines[0])
    return header["log_id"], {json.loads(l)["id"]: l for l in lines[1:]}


class Surveyor(threading.Thread):
    """Takes forced station surveys one after another until `total` are logged,
    reconnecting to mwdd whenever it goes away."""

    def __init__(self, socket_path, total):
        super().__init__(daemon=True)
        self.path, self.total = socket_path, total
        self.logged = []
        self.errors = 0

    def run(self):
        client = None
        md = 100.0
        while len(self.logged) < self.total:
            try:
                if client is None:
                    client = Client(self.path, timeout=2.0)
                    client.send('{"cmd":"watch","rate_hz":1}\n')
                client.send(json.dumps({"cmd": "survey", "md_m": md, "force": True}) + "\n")
                st = client.first("STATION", 3.0)
                if st and st.get("logged"):
                    self.logged.append(st["survey"]["id"])
                    md += 1.0
            except (OSError, ConnectionError, ValueError):
                self.errors += 1
                if client:
                    client.close()
                client = None
                time.sleep(0.2)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwd-uplink", required=True)
    args = ap.parse_args()
    t = Checks()
    wd = workdir("uplink-faults-")
    broker = Broker(wd).start()
    sub = Subscriber(wd, broker.port).start()
    d = Daemon(args.mwdd, wd, MWDD_CONFIG).start()
    up = Uplink(args.mwd_uplink, wd, uplink_config(d.socket, broker.port)).start()

    surveyor = Surveyor(d.socket, TOTAL)
    started = time.time()
    surveyor.start()
    # Faults on a timeline, while surveys are being taken and published.
    faults = ["broker", "uplink", "broker", "mwdd", "broker", "uplink", "broker", "broker"]
    step = 0
    for fault in faults:
        target = (step + 1) * TOTAL // (len(faults) + 1)
        wait_for(lambda: len(surveyor.logged) >= target, 60)
        step += 1
        if fault == "broker":
            broker.restart(down_s=0.7)
        elif fault == "uplink":
            up.stop(signal.SIGKILL)
            time.sleep(0.3)
            up.start()
        elif fault == "mwdd":
            d.stop(signal.SIGKILL)
            time.sleep(0.3)
            d.start()
        print(f"  fault {step}: {fault} at {len(surveyor.logged)} surveys logged", flush=True)
    surveyor.join(120)
    t.check(f"{TOTAL} surveys logged by mwdd through the faults", len(surveyor.logged) >= TOTAL,
            f"{len(surveyor.logged)}")
    log_id, records = log_records(d.state)
    last_id = max(records)

    def received_all():
        got = {(l, i) for l, i, _ in sub.surveys()}
        return all((log_id, i) in got for i in records)

    ok = wait_for(received_all, 60, step=0.5)
    took = time.time() - started
    got = sub.surveys()
    t.check("the subscriber received every survey of the log", ok,
            f"missing {sorted(i for i in records if (log_id, i) not in {(l, j) for l, j, _ in got})[:20]}")
    seen, order, dups = set(), [], 0
    for l, i, o in got:
        if (l, i) in seen:
            dups += 1
            continue
        seen.add((l, i))
        order.append(i)
    t.check("in id order once duplicates are removed", order == sorted(order), str(order[:50]))
    t.check("one log id on every survey, the log's", {l for l, _, _ in got} == {log_id})
    print(f"  {len(got)} survey messages for {len(records)} surveys: {dups} duplicates removed, "
          f"{took:.1f} s for the run", flush=True)

    exact = 0
    for topic, payload in sub.messages():
        if topic.endswith("/survey"):
            start = payload.index(b'"survey":') + len(b'"survey":')
            rec = payload[start:-1]
            if rec == records.get(json.loads(rec)["id"]) and crc_ok(rec):
                exact += 1
    t.check("every survey message carries the record byte for byte as logged (its crc32 checks)",
            exact == len(got), f"{exact} of {len(got)}")
    t.check("rig and well on every survey", all(o["rig"] == "rig-1" and o["well"] == "well-1" for _, _, o in got))

    cur = wait_for(lambda: (c := up.cursor()) and c["acked_id"] == last_id and c, 5)
    t.check("the cursor file ends at the last survey", cur and cur["log_id"] == log_id, json.dumps(up.cursor()))
    msgs = sub.messages()
    # Forwarded live (not the retained copy a reconnecting subscriber is given again).
    wills = [p for r, tp, p in sub.messages(with_retain=True) if not r and tp.endswith("/online") and p == b"false"]
    t.check("online went false by the last will after each SIGKILL of mwd-uplink", len(wills) >= 2, f"{len(wills)}")
    t.check("online is true again at the end", [p for tp, p in msgs if tp.endswith("/online")][-1:] == [b"true"])
    t.check("mwd-uplink is running", up.alive(), up.read_log()[-2000:])
    t.check("mwdd is running", d.alive())
    log = up.read_log()
    t.check("mwd-uplink logged the broker going away and coming back",
            "reconnecting in" in log or "next attempt in" in log, log[-1500:])
    up.stop()
    d.stop()
    sub.stop()
    broker.stop()
    t.finish()


if __name__ == "__main__":
    main()
