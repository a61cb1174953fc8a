#!/usr/bin/python3
"""mwd-uplink's backlog drain: how fast a long outage's surveys reach the
broker once it is back (figures, not a test: it asserts nothing about time;
the machine is shared).

mwdd starts with a survey log of N records (100,000 by default, written by
tests/uplink/survey_log_fill.py) and the simulated tool; mosquitto (Debian's,
on a free loopback port, persistence on as in docs/uplink.md) is up; then
mwd-uplink starts with an empty cursor and publishes the whole log. A
mosquitto_sub subscriber (QoS 1, %U time stamps only) receives every survey.

Printed, for each broker receive maximum (Mosquitto's max_inflight_messages:
20, its default, and 100):
  - drain rate, surveys/s: N over the time from the first survey's arrival
    at the subscriber to the last one's;
  - end to end: N over the time from mwd-uplink's start to the last arrival
    (start, the display socket, the broker connection included);
  - mwd-uplink's CPU (utime+stime) over the run, and its VmHWM.
The issue's target: at least 1,000 surveys/s to a local broker.

Run it by hand (not registered with CTest):

    cmake --build build/release -j2 --target mwdd mwd-uplink
    /usr/bin/python3 bench/uplink/uplink_drain_bench.py [BUILD_DIR] [--records N] [--repeat K]
"""
import argparse
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "uplink"))
from survey_log_fill import fill  # noqa: E402
from uplink_harness import MWDD_CONFIG, Broker, Daemon, Uplink, uplink_config, wait_for, workdir  # noqa: E402


def vm_hwm_kb(pid):
    for line in open(f"/proc/{pid}/status"):
        if line.startswith("VmHWM:"):
            return int(line.split()[1])
    return 0


def cpu_s(pid):
    f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(f[11]) + int(f[12])) / os.sysconf("SC_CLK_TCK")


def run_once(build, n, receive_max):
    wd = workdir("uplink-bench-")
    broker = Broker(wd, conf_extra="").start()
    # The harness' broker has max_inflight_messages 100; rewrite it for this run.
    broker.stop()
    conf = open(broker.conf).read().replace("max_inflight_messages 100", f"max_inflight_messages {receive_max}")
    open(broker.conf, "w").write(conf)
    broker.start()
    out = os.path.join(wd, "times.txt")
    sub = subprocess.Popen(["mosquitto_sub", "-h", "127.0.0.1", "-p", str(broker.port), "-i", "bench", "-c", "-q", "1",
                            "-t", "mwd/v1/+/+/survey", "-F", "%U"], stdout=open(out, "wb"), stderr=subprocess.DEVNULL)
    time.sleep(0.3)
    d = Daemon(os.path.join(build, "daemon", "mwdd"), wd, MWDD_CONFIG)
    fill(d.state, n)
    d.start(wait=60)
    up = Uplink(os.path.join(build, "uplink", "mwd-uplink"), wd, uplink_config(d.socket, broker.port))
    t_start = time.time()
    up.start()
    count = lambda: open(out, "rb").read().count(b"\n")  # noqa: E731
    ok = wait_for(lambda: count() >= n, 600, step=0.2)
    cpu = cpu_s(up.proc.pid)
    hwm = vm_hwm_kb(up.proc.pid)
    stamps = [float(x) for x in open(out).read().split()]
    up.stop()
    d.stop()
    sub.terminate()
    sub.wait()
    broker.stop()
    if not ok:
        return None
    first, last = stamps[0], stamps[n - 1]
    return {"rate": (n - 1) / (last - first), "e2e": n / (last - t_start), "cpu": cpu, "hwm_mb": hwm / 1024}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build", nargs="?", default=os.path.join(HERE, "..", "..", "build", "release"))
    ap.add_argument("--records", type=int, default=100000)
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args()
    print(f"mwd-uplink drain of {args.records} surveys to a local mosquitto (target: >= 1000 surveys/s)")
    for receive_max in (20, 100):
        for k in range(args.repeat):
            r = run_once(args.build, args.records, receive_max)
            if r is None:
                print(f"  receive maximum {receive_max:3d}: did not finish")
                continue
            print(f"  receive maximum {receive_max:3d}, run {k + 1}: drain {r['rate']:7.0f} surveys/s, "
                  f"end to end {r['e2e']:7.0f} surveys/s, mwd-uplink CPU {r['cpu']:.1f} s, VmHWM {r['hwm_mb']:.1f} MB",
                  flush=True)


if __name__ == "__main__":
    main()
