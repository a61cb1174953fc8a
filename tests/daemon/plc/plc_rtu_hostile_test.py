"""The Modbus-RTU slave on a hostile bus (docs/plc-registers.md,
"Robustness"): a master flooding garbage, other slaves' requests and replies
with only the 3.5 characters of silence between frames that the loop cannot
see (2 ms at 19200 baud), corrupted replies, requests glued to garbage. Every
request to our slave id after them is answered: a flood never stops the
answers for longer than one frame's silence. On a pseudo-terminal, against
plc_server_probe (slave 17)."""
import argparse
import os
import random
import select
import struct
import time
import tty

from plc_harness import *  # noqa: F401,F403

ap = argparse.ArgumentParser()
ap.add_argument("--probe", required=True)
ap.add_argument("--mwdd")
ap.add_argument("--mwd-sim")
args = ap.parse_args()
c = Checks()

SLAVE = 17
GAP_S = 0.002       # 3.5 characters at 19200 baud: legal between frames, below the slave's 5 ms
SILENCE_S = 0.006   # one frame's silence as the slave measures it (at least 5 ms)
ANSWER_S = 0.5      # an answer later than this counts as none

master, slave = os.openpty()
tty.setraw(master)
tty.setraw(slave)
CONFIG = """[plc]
enabled = false
[plc_rtu]
enabled = true
device = "%s"
baud = 19200
parity = "E"
slave_id = %d
""" % (os.ttyname(slave), SLAVE)

rng = random.Random(485)


def frame(body):
    return body + crc16(body)


def request(addr, fc=3, address=0, count=10):
    return frame(struct.pack(">BBHH", addr, fc, address, count))


def other_reply(addr, n):
    return frame(struct.pack(">BBB", addr, 3, 2 * n) + bytes(rng.randrange(256) for _ in range(2 * n)))


def drain():
    while select.select([master], [], [], 0)[0]:
        os.read(master, 4096)


def answer(expect_len, timeout=ANSWER_S):
    got = b""
    end = time.monotonic() + timeout
    while len(got) < expect_len:
        left = end - time.monotonic()
        if left <= 0 or not select.select([master], [], [], left)[0]:
            break
        got += os.read(master, 4096)
    return got


def good_reply(got, count=10):
    return len(got) == 5 + 2 * count and got[:3] == bytes([SLAVE, 3, 2 * count]) and crc16(got[:-2]) == got[-2:]


def garbage(n):
    return bytes(rng.randrange(256) for _ in range(n))


def flood(seconds, chunk=48):
    """Garbage with no silence the slave could see: a chunk every millisecond."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        os.write(master, garbage(chunk))
        time.sleep(0.001)


p = Probe(args.probe, CONFIG)
try:
    time.sleep(0.3)
    os.write(master, request(SLAVE))
    c.check("the slave answers", good_reply(answer(25)))

    # 1. Garbage floods, then one frame's silence, then our request.
    ok, worst = 0, 0.0
    for i in range(30):
        flood(0.05 + 0.01 * (i % 10))
        time.sleep(SILENCE_S)
        drain()
        t0 = time.monotonic()
        os.write(master, request(SLAVE, address=i))
        if good_reply(answer(25)):
            ok += 1
            worst = max(worst, time.monotonic() - t0)
    c.check("after a garbage flood and one frame's silence, every request is answered", ok == 30,
            f"{ok}/30, worst {worst * 1000:.0f} ms")

    # 2. A request glued to garbage, no silence at all: answered once the line is quiet.
    ok = 0
    for i in range(30):
        os.write(master, garbage(rng.randrange(5, 200)) + request(SLAVE, address=i))
        if good_reply(answer(25)):
            ok += 1
    c.check("a request glued to garbage is answered", ok == 30, f"{ok}/30")

    # 3. A busy bus: the master polls slaves 1..5 and they reply, with 2 ms
    #    gaps, some replies exceptions, some corrupted; our request after each.
    ok, n = 0, 120
    for i in range(n):
        other = 1 + i % 5
        os.write(master, request(other, count=4))
        time.sleep(GAP_S)
        kind = i % 4
        if kind == 0:
            reply = other_reply(other, 4)
        elif kind == 1:
            reply = frame(bytes([other, 0x83, 0x02]))
        elif kind == 2:  # FC16 request to the other slave and its reply
            os.write(master, frame(struct.pack(">BBHHB", other, 0x10, 0, 2, 4) + garbage(4)))
            time.sleep(GAP_S)
            reply = frame(struct.pack(">BBHH", other, 0x10, 0, 2))
        else:  # a reply corrupted on the wire
            reply = bytearray(other_reply(other, rng.randrange(1, 60)))
            reply[rng.randrange(len(reply))] ^= 1 << rng.randrange(8)
            reply = bytes(reply)
        os.write(master, reply)
        time.sleep(GAP_S)
        os.write(master, request(SLAVE, address=i % 100))
        if good_reply(answer(25)):
            ok += 1
        time.sleep(GAP_S)
    c.check("on a busy bus (2 ms gaps, other slaves' replies, corrupted ones) every request to us is answered",
            ok == n, f"{ok}/{n}")

    # 4. A master flooding other slaves' requests back to back, then ours.
    ok = 0
    for i in range(20):
        burst = b"".join(request(1 + j % 5, address=j) for j in range(rng.randrange(10, 60)))
        os.write(master, burst + request(SLAVE, address=i))
        if good_reply(answer(25)):
            ok += 1
    c.check("after a flood of other slaves' requests, ours is answered", ok == 20, f"{ok}/20")

    # 5. Never an answer to what is not a request to us.
    os.write(master, other_reply(SLAVE, 10))  # a reply that carries our address (an echo)
    time.sleep(GAP_S)
    os.write(master, request(2))
    c.check("no answer to a reply carrying our address, nor to another slave", answer(1, 0.3) == b"")

    os.write(master, request(SLAVE, count=40))
    got = answer(85)
    c.check("still serving at the end", good_reply(got, 40), got.hex())
finally:
    counters = p.stop()
print("counters:", counters)
c.check("probe exited cleanly", counters is not None and p.proc.returncode == 0, str(counters))
if c.failed:
    print(p.read_log())
c.finish()
