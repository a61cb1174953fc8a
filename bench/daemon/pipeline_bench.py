#!/usr/bin/env python3
"""End-to-end figures for mwdd, printed as a table (not a test: the machine is shared).

  throughput  the in-process simulated tool at a fixed high rate into the full pipeline,
              one display client reading everything: frames/s sustained, ring drops
  latency     at 1 kHz: frame receive time (the SURVEY "time") to the line being read
              by a client, p50 / p99
  poll100     mwdd polling mwd-sim over Modbus-RTU on a pty at 100 Hz: CPU % of one core and RSS

usage: pipeline_bench.py --mwdd BIN --mwd-sim BIN [--seconds S] [--rate HZ]
"""
import argparse
import datetime
import os
import socket
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "tests", "integration"))
from mwdd_harness import Daemon, DEFAULT_SCALES, start_rtu_sim  # noqa: E402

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


def status_of(path):
    s = socket.socket(socket.AF_UNIX)
    s.connect(path)
    s.sendall(b'{"cmd":"status"}\n')
    buf = b""
    import json
    deadline = time.time() + 5
    while time.time() < deadline:
        buf += s.recv(65536)
        for line in buf.split(b"\n")[:-1]:
            o = json.loads(line)
            if o.get("class") == "STATUS":
                s.close()
                return o
    raise RuntimeError("no STATUS")


def throughput(args):
    ring, out_lines, client_buffer = 65536, 65536, 16 << 20
    d = Daemon(args.mwdd, tempfile.mkdtemp(prefix="mwdd-bench-"),
               sim_config(args.rate, ring, out_lines, client_buffer)).start()
    s = socket.socket(socket.AF_UNIX)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4 << 20)
    s.connect(d.socket)
    time.sleep(1.0)  # warm up
    before = status_of(d.socket)
    t0 = time.time()
    nbytes = nlines = 0
    buf = bytearray(1 << 20)
    while time.time() - t0 < args.seconds:
        n = s.recv_into(buf)
        if n == 0:
            break
        nbytes += n
        nlines += buf.count(b"\n", 0, n)
    elapsed = time.time() - t0
    after = status_of(d.socket)
    s.close()
    d.stop()
    frames = after["frames"] - before["frames"]
    return {
        "rate_hz": args.rate, "frames_per_s": frames / elapsed, "lines_read_per_s": nlines / elapsed,
        "mb_per_s": nbytes / elapsed / 1e6, "ring_drops": after["ring_drops"] - before["ring_drops"],
        "output_drops": after["output_drops"] - before["output_drops"],
        "clients_dropped": after["clients_dropped"], "ring": ring, "out_lines": out_lines,
        "client_buffer": client_buffer,
    }


def latency(args):
    d = Daemon(args.mwdd, tempfile.mkdtemp(prefix="mwdd-lat-"), sim_config(1000, 4096, 8192, 1 << 20)).start()
    s = socket.socket(socket.AF_UNIX)
    s.connect(d.socket)
    lat = []
    buf = b""
    t0 = time.time()
    while time.time() - t0 < args.seconds:
        chunk = s.recv(65536)
        now = time.time()
        buf += chunk
        *lines, buf = buf.split(b"\n")
        for line in lines:
            i = line.find(b'"time":"')
            if not line.startswith(b'{"class":"SURVEY"') or i < 0:
                continue
            stamp = line[i + 8:i + 35].decode()
            t = datetime.datetime.strptime(stamp, "%Y-%m-%dT%H:%M:%S.%fZ").replace(
                tzinfo=datetime.timezone.utc).timestamp()
            lat.append((now - t) * 1e3)
    s.close()
    d.stop()
    lat.sort()
    return {"n": len(lat), "p50_ms": lat[len(lat) // 2], "p99_ms": lat[int(len(lat) * 0.99)], "max_ms": lat[-1]}


def poll100(args):
    wd = tempfile.mkdtemp(prefix="mwdd-poll-")
    sim, pty = start_rtu_sim(args.mwd_sim, wd, "--baud", "115200", "--scenario", "demo")
    cfg = f"""
[link]
kind = "rtu"
[rtu]
device = "{pty}"
baud = 115200
poll_rate_hz = 100
[display]
socket = "{{socket}}"
[state]
directory = "{{state}}"
""" + DEFAULT_SCALES
    d = Daemon(args.mwdd, wd, cfg).start()
    time.sleep(3.0)

    def cpu_ticks():
        f = open(f"/proc/{d.proc.pid}/stat").read().rsplit(")", 1)[1].split()
        return int(f[11]) + int(f[12])
    c0, t0 = cpu_ticks(), time.time()
    time.sleep(args.seconds)
    c1, t1 = cpu_ticks(), time.time()
    rss_kib = max(int(l.split()[1]) for l in open(f"/proc/{d.proc.pid}/status") if l.startswith("VmRSS"))
    hwm_kib = max(int(l.split()[1]) for l in open(f"/proc/{d.proc.pid}/status") if l.startswith("VmHWM"))
    st = status_of(d.socket)
    d.stop()
    sim.terminate()
    return {"cpu_percent": (c1 - c0) / CLK_TCK / (t1 - t0) * 100.0, "rss_mib": rss_kib / 1024,
            "peak_rss_mib": hwm_kib / 1024, "frames": st["frames"], "timeouts": st["link"]["timeouts"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwd-sim", required=True)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--rate", type=float, default=500000.0)
    ap.add_argument("--only", choices=["throughput", "latency", "poll100"])
    args = ap.parse_args()
    print(f"mwdd pipeline benchmark ({os.cpu_count()} cores, {args.seconds:.0f} s each)")
    if args.only in (None, "throughput"):
        r = throughput(args)
        print(f"throughput: source {r['rate_hz']:.0f} frames/s -> processed {r['frames_per_s']:.0f} frames/s, "
              f"client read {r['lines_read_per_s']:.0f} lines/s ({r['mb_per_s']:.1f} MB/s); ring drops "
              f"{r['ring_drops']}, output drops {r['output_drops']}, clients dropped {r['clients_dropped']} "
              f"(ring {r['ring']} frames, output {r['out_lines']} lines, client buffer {r['client_buffer'] >> 20} MiB)")
    if args.only in (None, "latency"):
        r = latency(args)
        print(f"latency at 1 kHz: frame receive -> line read by a client: p50 {r['p50_ms']:.3f} ms, "
              f"p99 {r['p99_ms']:.3f} ms, max {r['max_ms']:.3f} ms over {r['n']} frames")
    if args.only in (None, "poll100"):
        r = poll100(args)
        print(f"100 Hz Modbus-RTU polling of mwd-sim on a pty: CPU {r['cpu_percent']:.2f} % of one core, "
              f"RSS {r['rss_mib']:.1f} MiB (peak {r['peak_rss_mib']:.1f} MiB), {r['frames']} frames, "
              f"{r['timeouts']} timeouts")


if __name__ == "__main__":
    main()
