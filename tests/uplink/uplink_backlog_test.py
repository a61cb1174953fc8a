#!/usr/bin/env python3
"""The backlog: mwdd's survey log holds 100,000 records (written by
survey_log_fill.py, as after a long outage) while the broker is down.
mwd-uplink keeps trying, one log line per attempt; the broker comes up; the
whole backlog reaches the persistent subscriber (mosquitto_sub, QoS 1, its
session made before the outage), byte for byte as mwdd serves it, in id
order once duplicates are removed. The drain rate is printed (the benchmark
bench/uplink/uplink_drain_bench.py measures it on its own)."""
import argparse
import json
import os
import time

from survey_log_fill import fill
from uplink_harness import MWDD_CONFIG, Broker, Checks, Daemon, Subscriber, Uplink, uplink_config, wait_for, workdir


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwd-uplink", required=True)
    ap.add_argument("--records", type=int, default=100000)
    args = ap.parse_args()
    n = args.records
    t = Checks()
    wd = workdir("uplink-backlog-")
    broker = Broker(wd).start()
    sub = Subscriber(wd, broker.port, topic="mwd/v1/+/+/survey").start()
    broker.stop()  # the outage: the subscriber's session and the port stay

    d = Daemon(args.mwdd, wd, MWDD_CONFIG)
    log_id = fill(d.state, n)
    t0 = time.time()
    d.start(wait=60)
    print(f"  mwdd started with {n} records in its log in {time.time() - t0:.1f} s", flush=True)
    up = Uplink(args.mwd_uplink, wd, uplink_config(d.socket, broker.port)).start()
    time.sleep(3.0)
    log = up.read_log()
    attempts = log.count("cannot connect to the MQTT broker")
    t.check("while the broker is down mwd-uplink says so, one line per attempt (delay 0.2 s doubling to 1 s)",
            1 <= attempts <= 8, f"{attempts} lines in 3 s: {log[-800:]}")
    t.check("nothing is acknowledged while the broker is down", (up.cursor() or {}).get("acked_id", 0) == 0,
            json.dumps(up.cursor()))

    started = time.time()
    broker.start()
    count = lambda: open(sub.out, "rb").read().count(b"/rig-1/well-1/survey\t")  # noqa: E731
    done = wait_for(lambda: count() >= n, 240, step=0.5)
    elapsed = time.time() - started
    t.check(f"{n} survey messages arrived after the broker came up", done, f"{count()} arrived")
    print(f"  drain: {n} surveys in {elapsed:.1f} s after the broker started = {n / elapsed:.0f} surveys/s "
          f"(broker start, reconnect and subscriber included)", flush=True)

    got = sub.surveys()
    ids, seen, dups = [], set(), 0
    for l, i, _ in got:
        if (l, i) in seen:
            dups += 1
            continue
        seen.add((l, i))
        ids.append(i)
    t.check("every record, in id order once duplicates are removed", ids == list(range(1, n + 1)),
            f"{len(ids)} distinct, first gap near {next((k + 1 for k, v in enumerate(ids) if v != k + 1), None)}")
    t.check("one log id, the log's", {l for l, _, _ in got} == {log_id})
    print(f"  {dups} duplicates", flush=True)
    lines = open(os.path.join(d.state, "surveys.jsonl"), "rb").read().split(b"\n")[1:-1]
    exact = 0
    for topic, payload in sub.messages()[:2000]:
        start = payload.index(b'"survey":') + len(b'"survey":')
        rec = payload[start:-1]
        if rec == lines[json.loads(rec)["id"] - 1]:
            exact += 1
    t.check("the records as logged, byte for byte (first 2000 checked)", exact == min(2000, len(got)), f"{exact}")
    cur = wait_for(lambda: (c := up.cursor()) and c["acked_id"] == n and c, 5)
    t.check("the cursor ends at the last record", bool(cur), json.dumps(up.cursor()))
    t.check("mwd-uplink and mwdd are running", up.alive() and d.alive())
    up.stop()
    d.stop()
    sub.stop()
    broker.stop()
    t.finish()


if __name__ == "__main__":
    main()
