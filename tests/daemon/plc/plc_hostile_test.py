"""The PLC port under a hostile rig network (docs/plc-registers.md,
"Robustness"): mwdd serves the legitimate PLC, at 127.0.0.1 polling every
200 ms, while hostile peers at 127.0.0.2 to 127.0.0.9 (all loopback) try to
take its connection slots, each mix once with `allow = ["127.0.0.1/32"]` and
once with no allow list:

  40 silent connections; 40 connections with half an MBAP header; a byte
  every second; garbage; FC16 writes; 8 peers polling every 50 ms with valid
  reads (three connections each, one more than max_per_source).

Throughout, the PLC gets at least 95 % of its reads answered, each within
2 s, its connection is never evicted, and mwdd's open file descriptors return
to their baseline afterwards, without the hostile peers closing theirs: mwdd
closes them itself. Every request loop is bounded in time and talks only to
the loopback."""
import argparse
import os
import random
import socket
import struct
import threading
import time

from plc_harness import *  # noqa: F401,F403
from mwdd_harness import DEFAULT_SCALES  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--probe")
ap.add_argument("--mwdd", required=True)
ap.add_argument("--mwd-sim")
args = ap.parse_args()
c = Checks()

HOSTILE = [f"127.0.0.{i}" for i in range(2, 10)]
MIX_S = 3.0          # how long each mix attacks
POLL_S = 0.2         # the legitimate PLC's poll period
REPLY_S = 2.0        # a read not answered within this is a miss
FIRST_REQUEST_S = 2.0
REQUEST_S = 1.0
DIAG_REFUSED, DIAG_EVICTED, DIAG_DEADLINE, DIAG_REPLACED = 31, 37, 38, 39

CONFIG = """
[link]
kind = "sim"
[sim]
scenario = "demo"
rate_hz = 100
[display]
socket = "{socket}"
[state]
directory = "{state}"
[plc]
bind = "127.0.0.1"
port = %d
first_request_timeout_s = %s
request_timeout_s = %s
%s
""" + DEFAULT_SCALES


def open_fds(pid):
    return len(os.listdir(f"/proc/{pid}/fd"))


def connect_from(src, port, timeout=2.0):
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.settimeout(timeout)
    s.bind((src, 0))
    s.connect(("127.0.0.1", port))
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    return s


class Plc(threading.Thread):
    """The legitimate PLC: reads registers 0..39 every 200 ms and reconnects
    when its connection goes. Counts reads asked, reads answered within 2 s,
    and reconnections; keeps the latest diagnostics registers."""

    def __init__(self, port):
        super().__init__(daemon=True)
        self.port = port
        # mwdd listens once it is up; if another test's socket took the free port
        # meanwhile, it retries the bind every 5 s.
        end = time.monotonic() + 12.0
        while True:
            try:
                self.s = connect_from("127.0.0.1", port)
                break
            except ConnectionRefusedError:
                if time.monotonic() > end:
                    raise
                time.sleep(0.1)
        self.lock = threading.Lock()
        self.running = True
        self.reset()
        self.reconnects = 0
        self.regs = None
        self.tid = 0

    def reset(self):
        with self.lock:
            self.asked = 0
            self.answered = 0
            self.worst = 0.0
            self.misses = []

    def stats(self):
        with self.lock:
            return self.asked, self.answered, self.worst, list(self.misses)

    def read_once(self):
        self.tid = (self.tid + 1) & 0xFFFF
        t0 = time.monotonic()
        if self.s is None:
            self.s = connect_from("127.0.0.1", self.port, REPLY_S)
            self.reconnects += 1
        self.s.settimeout(REPLY_S)
        self.s.sendall(mbap(self.tid, read_pdu(3, 0, 40)))
        rtid, _, pdu = recv_reply(self.s, max(0.01, REPLY_S - (time.monotonic() - t0)))
        if rtid != self.tid or pdu[0] != 3 or pdu[1] != 80:
            raise AssertionError(f"bad reply {rtid} {pdu[:2].hex()}")
        return time.monotonic() - t0, list(struct.unpack(">40H", pdu[2:]))

    def run(self):
        next_t = time.monotonic()
        while self.running:
            try:
                took, regs = self.read_once()
                ok = took <= REPLY_S
                with self.lock:  # a read is counted once it is over, answered or not
                    self.asked += 1
                    self.answered += ok
                    self.worst = max(self.worst, took)
                    self.regs = regs
                    if not ok:
                        self.misses.append(f"{took:.2f} s")
            except Exception as e:  # noqa: BLE001 - a miss, whatever the cause
                with self.lock:
                    self.asked += 1
                    self.misses.append(repr(e))
                if self.s is not None:
                    self.s.close()
                self.s = None
            next_t += POLL_S
            time.sleep(max(0.0, next_t - time.monotonic()))

    def diag(self):
        with self.lock:
            return list(self.regs) if self.regs else [0] * 40


class Hostile:
    """Workers that attack until stop(); `held` are sockets left open at the end."""

    def __init__(self):
        self.stopping = threading.Event()
        self.threads = []
        self.held = []
        self.lock = threading.Lock()
        self.connects = 0

    def keep(self, s):
        with self.lock:
            self.held.append(s)
            self.connects += 1

    def worker(self, fn, *a):
        t = threading.Thread(target=self.guard, args=(fn, *a), daemon=True)
        self.threads.append(t)
        t.start()

    def guard(self, fn, *a):
        """Runs fn(sock) on a fresh connection, again whenever mwdd closes it."""
        while not self.stopping.is_set():
            try:
                s = connect_from(a[0], a[1])
            except OSError:
                self.stopping.wait(0.05)
                continue
            self.keep(s)
            try:
                fn(s, *a[2:])
            except OSError:
                pass
            self.stopping.wait(0.02)

    def stop(self, close_held=True):
        self.stopping.set()
        for t in self.threads:
            t.join(5)
        if close_held:
            self.close()

    def close(self):
        with self.lock:
            for s in self.held:
                try:
                    s.close()
                except OSError:
                    pass
            self.held = []


def silent(port, h):
    for i in range(40):
        try:
            h.keep(connect_from(HOSTILE[i % 8], port))
        except OSError:
            pass


def half_mbap(port, h):
    for i in range(40):
        try:
            s = connect_from(HOSTILE[i % 8], port)
            s.sendall(struct.pack(">HH", i, 0)[:3])  # 3 of the header's 7 bytes
            h.keep(s)
        except OSError:
            pass


def trickle(s, stop):
    frame = mbap(1, read_pdu(3, 0, 10))
    i = 0
    while not stop.is_set():
        s.sendall(frame[i % len(frame):i % len(frame) + 1])
        i += 1
        if stop.wait(1.0):
            return


def garbage(s, stop, rng):
    while not stop.is_set():
        s.sendall(bytes(rng.randrange(256) for _ in range(rng.randrange(1, 64))))
        if stop.wait(0.1):
            return


def fc16(s, stop):
    tid = 0
    while not stop.is_set():
        tid = (tid + 1) & 0xFFFF
        pdu = struct.pack(">BHHB", 0x10, 10, 2, 4) + b"\x00\x01\x00\x02"
        s.sendall(mbap(tid, pdu))
        _, _, reply = recv_reply(s, 2.0)
        if reply[:2] != b"\x90\x01":
            raise OSError("unexpected reply " + reply.hex())
        if stop.wait(0.01):
            return


def poll_fast(s, stop):
    tid = 0
    while not stop.is_set():
        tid = (tid + 1) & 0xFFFF
        raw_read(s, 0, 40, tid=tid)
        if stop.wait(0.05):
            return


def attack(name, port, h):
    stop = h.stopping
    if name == "40 silent connections":
        silent(port, h)
    elif name == "40 connections with half an MBAP header":
        half_mbap(port, h)
    elif name == "a byte every second":
        for i in range(16):
            h.worker(trickle, HOSTILE[i % 8], port, stop)
    elif name == "garbage":
        for i in range(16):
            h.worker(garbage, HOSTILE[i % 8], port, stop, random.Random(502 + i))
    elif name == "FC16 writes":
        for i in range(16):
            h.worker(fc16, HOSTILE[i % 8], port, stop)
    elif name == "8 peers polling every 50 ms":
        for i in range(24):
            h.worker(poll_fast, HOSTILE[i % 8], port, stop)


MIXES = ["40 silent connections", "40 connections with half an MBAP header", "a byte every second", "garbage",
         "FC16 writes", "8 peers polling every 50 ms"]


def run(allow):
    label = "allow 127.0.0.1/32" if allow else "no allow list"
    port = free_port()
    wd = workdir("mwdd-plc-hostile-")
    d = Daemon(args.mwdd, wd, CONFIG % (port, FIRST_REQUEST_S, REQUEST_S,
                                        'allow = ["127.0.0.1/32"]' if allow else ""))
    d.start()
    plc = None
    try:
        plc = Plc(port)
        plc.start()
        time.sleep(1.0)
        baseline = open_fds(d.proc.pid)
        for name in MIXES:
            before = plc.diag()
            reconnects = plc.reconnects
            plc.reset()
            h = Hostile()
            attack(name, port, h)
            time.sleep(MIX_S)
            # The one-shot mixes leave their sockets open: mwdd must close them itself.
            left_open = name in MIXES[:2]
            h.stop(close_held=not left_open)
            end = time.monotonic() + FIRST_REQUEST_S + 4.0
            while time.monotonic() < end and open_fds(d.proc.pid) != baseline:
                time.sleep(0.1)
            fds = open_fds(d.proc.pid)
            h.close()
            time.sleep(2 * POLL_S)
            asked, answered, worst, misses = plc.stats()
            after = plc.diag()
            delta = {r: (after[r] - before[r]) & 0xFFFF for r in (DIAG_BAD, DIAG_EXC, DIAG_REFUSED, DIAG_EVICTED,
                                                                    DIAG_DEADLINE, DIAG_REPLACED)}
            tag = f"{label}, {name}:"
            c.check(f"{tag} the PLC got >= 95 % of its reads answered within 2 s",
                    asked > 0 and answered >= 0.95 * asked,
                    f"{answered}/{asked}, misses {misses[:5]}")
            c.check(f"{tag} the PLC's connection was never closed", plc.reconnects == reconnects,
                    f"{plc.reconnects - reconnects} reconnections")
            c.check(f"{tag} mwdd's open fds back to the baseline ({baseline})", fds == baseline,
                    f"{fds} open; hostile connects {h.connects}; counters {delta}")
            if allow:
                c.check(f"{tag} every hostile connection refused at accept (register 31)",
                        h.connects == 0 or delta[DIAG_REFUSED] >= min(h.connects, 16)
                        and delta[DIAG_EVICTED] == delta[DIAG_DEADLINE] == delta[DIAG_REPLACED] == 0,
                        f"connects {h.connects}, counters {delta}")
            elif name in MIXES[:3]:
                c.check(f"{tag} closed by deadline, replacement or eviction (registers 37-39)",
                        delta[DIAG_DEADLINE] + delta[DIAG_EVICTED] + delta[DIAG_REPLACED] >= (40 if name in MIXES[:2] else 16),
                        str(delta))
            elif name == "garbage":
                c.check(f"{tag} bad frames counted (register 34)", delta[DIAG_BAD] > 0, str(delta))
            elif name == "FC16 writes":
                c.check(f"{tag} writes answered with exception 01 (register 35)", delta[DIAG_EXC] > 16, str(delta))
            else:
                c.check(f"{tag} the third connection of each peer replaced its own (register 39)",
                        delta[DIAG_REPLACED] >= 8, str(delta))
            print(f"     {tag} PLC {answered}/{asked} answered, worst {worst * 1000:.0f} ms; "
                  f"hostile connects {h.connects}; counters {delta}", flush=True)
    finally:
        if plc is not None:
            plc.running = False
            plc.join(5)
        rc = d.stop()
    c.check(f"{label}: mwdd stopped cleanly", rc == 0, f"rc {rc}")
    log = d.read_log()
    if allow:
        c.check(f"{label}: refusals logged, rate-limited", "not in plc.allow" in log and
                log.count("not in plc.allow") <= 10, f"{log.count('not in plc.allow')} lines")
    else:
        c.check(f"{label}: closes logged, rate-limited",
                "closed for a newer one from the same address" in log and log.count("PLC connection from") <= 40,
                f"{log.count('PLC connection from')} lines")
    if c.failed:
        print(log[-3000:])


run(allow=False)
run(allow=True)
c.finish()
