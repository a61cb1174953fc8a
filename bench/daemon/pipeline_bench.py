#!/usr/bin/env python3
"""End-to-end figures for mwdd, printed as a table (not a test: the machine is shared).

  throughput  the in-process simulated tool at a fixed high rate into the full pipeline,
              one display client reading everything: frames/s sustained, ring drops
  latency     at 1 kHz: frame receive time (the SURVEY "time") to the line being read
              by a client, p50 / p99
  poll100     mwdd polling mwd-sim over Modbus-RTU on a pty at 100 Hz: CPU % of one core and RSS

  poll100c    the same with one display client reading every line
  poll100w    the same with `mwdctl watch` (throttled to its default 5 Hz), the rig display
  client      poll100 and poll100c alternated --repeat times, side by side: what one client
              reading every line costs (median and range), with the wake-ups per poll of each
              thread (voluntary context switches), and the frame-to-line latency of a client
              reading every line of the simulated link at 100 Hz (p50 / p99)

The reading client is bench/daemon/display_reader (C++; --reader BIN): a Python
client cannot read 150 MB/s of JSON and would itself be dropped.

usage: pipeline_bench.py --mwdd BIN --mwd-sim BIN [--reader BIN] [--mwdctl BIN] [--seconds S] [--rate HZ]
                         [--ring N] [--out-lines N] [--client-buffer BYTES] [--no-rtu-pipeline]
                         [--repeat N] [--only MODE]
"""
import argparse
import datetime
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tests", "integration"))
from mwdd_harness import Daemon, DEFAULT_SCALES, start_rtu_sim, status_of  # noqa: E402

CLK_TCK = os.sysconf("SC_CLK_TCK")


def sim_config(rate, ring, out_lines, client_buffer):
    return f"""
[link]
kind = "sim"
[sim]
scenario = "demo"
rate_hz = {rate}
rpm = 60
[reference]
mode = "fixed"
azimuth_deg = 30
[display]
socket = "{{socket}}"
client_buffer_bytes = {client_buffer}
[state]
directory = "{{state}}"
[pipeline]
ring_frames = {ring}
output_lines = {out_lines}
""" + DEFAULT_SCALES


def run_reader(args, sock, seconds, warmup, *extra):
    out = subprocess.run([args.reader, sock, "--warmup", str(warmup), "--seconds", str(seconds), *extra],
                         check=True, capture_output=True, text=True, timeout=seconds + warmup + 30).stdout
    return json.loads(out)


def throughput(args):
    ring, out_lines, client_buffer = args.ring, args.out_lines, args.client_buffer
    d = Daemon(args.mwdd, tempfile.mkdtemp(prefix="mwdd-bench-"),
               sim_config(args.rate, ring, out_lines, client_buffer)).start()
    warmup = 1.0
    reader = subprocess.Popen([args.reader, d.socket, "--warmup", str(warmup), "--seconds", str(args.seconds)],
                              stdout=subprocess.PIPE, text=True)
    time.sleep(warmup)
    before = status_of(d.socket)
    t0 = time.time()
    time.sleep(args.seconds)
    after = status_of(d.socket)
    elapsed = time.time() - t0
    r = json.loads(reader.communicate(timeout=30)[0])
    threads = thread_cpu(d.proc.pid)
    d.stop()
    frames = after["frames"] - before["frames"]
    return {
        "rate_hz": args.rate, "frames_per_s": frames / elapsed, "lines_read_per_s": r["lines_per_s"],
        "mb_per_s": r["mb_per_s"], "ring_drops": after["ring_drops"] - before["ring_drops"],
        "output_drops": after["output_drops"] - before["output_drops"],
        "clients_dropped": after["clients_dropped"], "reader_eof": r["eof"], "seq_missing": r["seq_missing"],
        "ring": ring, "out_lines": out_lines, "client_buffer": client_buffer, "threads": threads,
    }


def thread_runtime_ns(pid):
    """Time on a CPU per thread so far, in ns, from schedstat (exact, unlike the tick-sampled utime+stime)."""
    out = {}
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            out[tid] = int(open(f"/proc/{pid}/task/{tid}/schedstat").read().split()[0])
        except (OSError, ValueError, IndexError):
            continue
    return out


def thread_cpu(pid):
    """CPU seconds per thread so far (utime+stime), by thread name."""
    out = {}
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            f = open(f"/proc/{pid}/task/{tid}/stat").read()
        except OSError:
            continue
        name = f[f.index("(") + 1:f.rindex(")")]
        rest = f.rsplit(")", 1)[1].split()
        out[f"{name}:{tid}"] = (int(rest[11]) + int(rest[12])) / CLK_TCK
    return out


def thread_switches(pid):
    """Voluntary context switches per thread so far (each is one sleep, and so one wake-up), by name:tid."""
    out = {}
    for tid in os.listdir(f"/proc/{pid}/task"):
        try:
            lines = open(f"/proc/{pid}/task/{tid}/status").read().splitlines()
        except OSError:
            continue
        fields = dict(l.split(":", 1) for l in lines if ":" in l)
        out[f"{fields['Name'].strip()}:{tid}"] = int(fields["voluntary_ctxt_switches"])
    return out


def latency(args, rate=1000):
    d = Daemon(args.mwdd, tempfile.mkdtemp(prefix="mwdd-lat-"), sim_config(rate, 4096, 2048, 1 << 20)).start()
    r = run_reader(args, d.socket, args.seconds, 1.0, "--latency")
    d.stop()
    return {"n": r["latency_n"], "p50_ms": r["p50_ms"], "p99_ms": r["p99_ms"], "max_ms": r["max_ms"]}


def poll100(args, client=None):
    wd = tempfile.mkdtemp(prefix="mwdd-poll-")
    sim, pty = start_rtu_sim(args.mwd_sim, wd, "--baud", "115200", "--scenario", "demo")
    cfg = f"""
[link]
kind = "rtu"
[rtu]
device = "{pty}"
baud = 115200
poll_rate_hz = 100
pipeline = {"true" if args.rtu_pipeline else "false"}
[display]
socket = "{{socket}}"
[state]
directory = "{{state}}"
""" + DEFAULT_SCALES
    d = Daemon(args.mwdd, wd, cfg).start()
    reader = None
    if client == "all":
        reader = subprocess.Popen([args.reader, d.socket, "--warmup", "0", "--seconds", str(args.seconds + 10)],
                                  stdout=subprocess.PIPE, text=True)
    elif client == "watch":
        reader = subprocess.Popen([args.mwdctl, "watch", "--plain", "--socket", d.socket], stdout=subprocess.DEVNULL)
    time.sleep(3.0)

    def cpu_ticks():
        f = open(f"/proc/{d.proc.pid}/stat").read().rsplit(")", 1)[1].split()
        return int(f[11]) + int(f[12])
    c0, t0, th0, r0 = cpu_ticks(), time.time(), thread_cpu(d.proc.pid), thread_runtime_ns(d.proc.pid)
    w0 = thread_switches(d.proc.pid)
    time.sleep(args.seconds)
    c1, t1, th1, r1 = cpu_ticks(), time.time(), thread_cpu(d.proc.pid), thread_runtime_ns(d.proc.pid)
    w1 = thread_switches(d.proc.pid)
    rss_kib = max(int(l.split()[1]) for l in open(f"/proc/{d.proc.pid}/status") if l.startswith("VmRSS"))
    hwm_kib = max(int(l.split()[1]) for l in open(f"/proc/{d.proc.pid}/status") if l.startswith("VmHWM"))
    st = status_of(d.socket)
    if reader:
        reader.kill()
        reader.wait()
    d.stop()
    sim.terminate()
    per_thread = {k: round((th1[k] - th0.get(k, 0.0)) / (t1 - t0) * 100.0, 2) for k in th1}
    run_ns = sum(r1[k] - r0.get(k, 0) for k in r1)
    polls = 100.0 * (t1 - t0)  # the link polls at 100 Hz (timeouts: none, see "timeouts")
    wakeups = {k: round((w1[k] - w0.get(k, 0)) / polls, 2) for k in w1 if w1[k] != w0.get(k, 0)}
    return {"wakeups_per_poll": wakeups, "wakeups_total": round(sum(wakeups.values()), 2),"cpu_percent": (c1 - c0) / CLK_TCK / (t1 - t0) * 100.0, "rss_mib": rss_kib / 1024,
            "sched_percent": run_ns / 1e9 / (t1 - t0) * 100.0,
            "threads": per_thread,
            "peak_rss_mib": hwm_kib / 1024, "frames": st["frames"], "timeouts": st["link"]["timeouts"]}


def median_range(values):
    v = sorted(values)
    return f"{v[len(v) // 2]:.2f} % ({v[0]:.2f} .. {v[-1]:.2f})"


def client_cost(args):
    """No client and one client reading every line, alternated (the machine drifts), side by side."""
    runs = {None: [], "all": []}
    for i in range(args.repeat):
        for client in (None, "all"):
            r = poll100(args, client=client)
            runs[client].append(r)
            print(f"  run {i + 1} {'one client' if client else 'no client '}: CPU {r['sched_percent']:.2f} % "
                  f"(utime+stime {r['cpu_percent']:.2f} %), wake-ups per poll {r['wakeups_total']}: "
                  f"{r['wakeups_per_poll']}", flush=True)
    lat = latency(args, rate=100)
    none, one = runs[None], runs["all"]
    print(f"100 Hz Modbus-RTU polling, CPU % of one core (schedstat), median (range) over {args.repeat} runs:")
    print(f"  no client {median_range([r['sched_percent'] for r in none])}   "
          f"one client reading every line {median_range([r['sched_percent'] for r in one])}")
    print(f"  wake-ups per poll (median): no client {sorted(r['wakeups_total'] for r in none)[len(none) // 2]}   "
          f"one client {sorted(r['wakeups_total'] for r in one)[len(one) // 2]}")
    print(f"  frame-to-line latency of a client reading every line (simulated link, 100 Hz): "
          f"p50 {lat['p50_ms']:.3f} ms, p99 {lat['p99_ms']:.3f} ms, max {lat['max_ms']:.3f} ms over {lat['n']} frames")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwd-sim", required=True)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--rate", type=float, default=500000.0)
    ap.add_argument("--reader", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                                      "build", "release", "bench", "daemon", "display_reader"))
    ap.add_argument("--repeat", type=int, default=1, help="poll100*: runs of each (the VM is noisy): median and range")
    ap.add_argument("--no-rtu-pipeline", dest="rtu_pipeline", action="store_false",
                    help="poll100*: rtu.pipeline = false (each reply waited for: two wake-ups per poll)")
    ap.add_argument("--mwdctl", help="for poll100w; default: beside --mwdd in the build tree")
    ap.add_argument("--ring", type=int, default=4096, help="pipeline.ring_frames for throughput")
    ap.add_argument("--out-lines", type=int, default=2048, help="pipeline.output_lines for throughput")
    ap.add_argument("--client-buffer", type=int, default=1 << 20, help="display.client_buffer_bytes for throughput")
    ap.add_argument("--only", choices=["throughput", "latency", "poll100", "poll100c", "poll100w", "client"])
    args = ap.parse_args()
    if args.mwdctl is None:
        args.mwdctl = os.path.join(os.path.dirname(os.path.abspath(args.mwdd)), "..", "tools", "mwdctl", "mwdctl")
    print(f"mwdd pipeline benchmark ({os.cpu_count()} cores, {args.seconds:.0f} s each)")
    if args.only in (None, "throughput"):
        r = throughput(args)
        print(f"throughput: source {r['rate_hz']:.0f} frames/s -> processed {r['frames_per_s']:.0f} frames/s, "
              f"client read {r['lines_read_per_s']:.0f} lines/s ({r['mb_per_s']:.1f} MB/s); ring drops "
              f"{r['ring_drops']}, output drops {r['output_drops']}, clients dropped {r['clients_dropped']} "
              f"(ring {r['ring']} frames, output {r['out_lines']} lines, client buffer {r['client_buffer'] / 2**20:g} MiB); "
              f"reader: {r['seq_missing']} SURVEY seq missing, {'EOF (dropped)' if r['reader_eof'] else 'not dropped'}")
        print(f"  thread CPU s: {r['threads']}")
    if args.only == "client":
        client_cost(args)
        return
    if args.only in (None, "latency"):
        r = latency(args)
        print(f"latency at 1 kHz: frame receive -> line read by a client: p50 {r['p50_ms']:.3f} ms, "
              f"p99 {r['p99_ms']:.3f} ms, max {r['max_ms']:.3f} ms over {r['n']} frames")
    clients = {"poll100": (None, "no client"), "poll100w": ("watch", "mwdctl watch at 5 Hz"),
               "poll100c": ("all", "one client reading every line")}
    for mode in ("poll100", "poll100w", "poll100c"):
        if args.only not in (None, mode):
            continue
        client, what = clients[mode]
        runs = []
        for _ in range(args.repeat):
            r = poll100(args, client=client)
            runs.append(r["sched_percent"])
            print(f"100 Hz Modbus-RTU polling of mwd-sim on a pty, {what}: "
                  f"CPU {r['cpu_percent']:.2f} % of one core (utime+stime; schedstat run time {r['sched_percent']:.2f} %), "
                  f"RSS {r['rss_mib']:.1f} MiB (peak {r['peak_rss_mib']:.1f} MiB), {r['frames']} frames, "
                  f"{r['timeouts']} timeouts; per thread %: {r['threads']}; wake-ups per poll "
                  f"{r['wakeups_total']}: {r['wakeups_per_poll']}", flush=True)
        if len(runs) > 1:
            runs.sort()
            print(f"  {what}: median {runs[len(runs) // 2]:.2f} %, range {runs[0]:.2f} .. {runs[-1]:.2f} % "
                  f"over {len(runs)} runs (schedstat)")


if __name__ == "__main__":
    main()
