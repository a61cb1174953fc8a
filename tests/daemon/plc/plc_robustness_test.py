"""Hostile and awkward PLCs: a client cap that evicts, slow-loris and idle
connections, random bytes, wrong MBAP lengths and protocol ids, unknown
function codes, a PLC that stops reading its replies. Each gets an exception
or a disconnect, and a well-behaved PLC polling all along keeps being
answered promptly. (Many peers at other addresses, the allow list and the
per-address limit: plc_hostile_test.py.)"""
import argparse
import os
import random
import socket
import struct
import threading
import time

from plc_harness import *  # noqa: F401,F403

ap = argparse.ArgumentParser()
ap.add_argument("--probe", required=True)
ap.add_argument("--mwdd", required=True)
ap.add_argument("--mwd-sim")  # given to every PLC test; used by plc_tcp
args = ap.parse_args()
c = Checks()

p = Probe(args.probe, """[plc]
port = 0
max_clients = 4
max_per_source = 4   # every peer here is 127.0.0.1
idle_timeout_s = 2.0
request_timeout_s = 1.0
first_request_timeout_s = 3.0
max_pending_reply_bytes = 2048
""")


class Poller(threading.Thread):
    """A good PLC polling 125 registers every 5 ms; records the worst reply time."""

    def __init__(self, port):
        super().__init__(daemon=True)
        self.s = connect(port)
        self.stop = False
        self.worst = 0.0
        self.n = 0
        self.error = None

    def run(self):
        try:
            while not self.stop:
                t0 = time.time()
                raw_read(self.s, 0, 125, tid=self.n & 0xFFFF)
                self.worst = max(self.worst, time.time() - t0)
                self.n += 1
                time.sleep(0.005)
        except Exception as e:  # noqa: BLE001
            self.error = repr(e)


def diag(port):
    s = connect(port)
    r = raw_read(s, 0, 40)
    s.close()
    return r


try:
    good = Poller(p.port)
    good.start()
    time.sleep(0.2)

    # Slow-loris: a header announcing 253 bytes of PDU, then a byte every 0.3 s.
    loris = connect(p.port)
    loris.sendall(struct.pack(">HHHB", 1, 0, 254, 1) + b"\x03")
    t0 = time.time()
    closed = False
    while time.time() - t0 < 5.0:
        try:
            loris.sendall(b"\x00")
        except OSError:
            closed = True
            break
        loris.settimeout(0.3)
        try:
            if loris.recv(100) == b"":
                closed = True
                break
        except socket.timeout:
            pass
        except OSError:
            closed = True
            break
    c.check("slow-loris closed after plc.request_timeout_s", closed and 0.8 < time.time() - t0 < 2.8,
            f"after {time.time() - t0:.2f} s")
    c.check("deadline closes counted (register 38)", diag(p.port)[DIAG_DEADLINE] >= 1)

    # Idle connection after one request: also closed.
    idle = connect(p.port)
    raw_read(idle, 0, 1)
    c.check("idle connection closed", closed_by_peer(idle, 5.0))
    c.check("idle closes counted (register 33)", diag(p.port)[DIAG_IDLE] >= 1)

    # Random bytes: an exception or a disconnect, never a hang of the others.
    rng = random.Random(1502)
    outcomes = {"exception": 0, "closed": 0, "reply": 0, "silent": 0}
    for i in range(40):
        s = connect(p.port)
        junk = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 300)))
        s.sendall(junk)
        try:
            s.settimeout(1.5)
            data = s.recv(300)
            if data == b"":
                outcomes["closed"] += 1
            elif len(data) >= 9 and data[7] & 0x80:
                outcomes["exception"] += 1
            else:
                outcomes["reply"] += 1
        except socket.timeout:
            outcomes["silent"] += 1  # a partial frame waiting: the idle timeout will close it
        except OSError:
            outcomes["closed"] += 1
        s.close()
    c.check("random bytes: exception or disconnect (or waiting for the rest)",
            outcomes["reply"] == 0 and outcomes["closed"] + outcomes["exception"] > 0, str(outcomes))

    # Wrong MBAP lengths and protocol ids: disconnected.
    for name, frame in [("length 0", mbap(1, b"", length=0)), ("length 1", mbap(1, b"", length=1)),
                        ("length 255", mbap(1, read_pdu(3, 0, 1), length=255)),
                        ("length 0xFFFF", mbap(1, read_pdu(3, 0, 1), length=0xFFFF)),
                        ("protocol id 1", mbap(1, read_pdu(3, 0, 1), protocol=1))]:
        s = connect(p.port)
        s.sendall(frame)
        c.check(f"MBAP {name}: disconnected", closed_by_peer(s, 2.0))
        s.close()
    c.check("bad frames counted (register 34)", diag(p.port)[DIAG_BAD] >= 5)

    # A length that claims more than was sent waits (then the idle timeout); a
    # length shorter than the PDU splits it, and the remainder is a bad header.
    s = connect(p.port)
    s.sendall(mbap(5, read_pdu(3, 0, 1), length=4))  # unit + 3 PDU bytes: FC03 too short -> 03
    tid, unit, reply = recv_reply(s)
    c.check("short MBAP length: exception 03", reply == bytes([0x83, 0x03]), reply.hex())
    s.close()

    # Unknown function codes, pipelined in one segment: one exception each, in order.
    s = connect(p.port)
    s.sendall(b"".join(mbap(100 + fc, bytes([fc, 0, 0])) for fc in (0x07, 0x2B, 0x41, 0x64, 0x7F)))
    replies = [recv_reply(s) for _ in range(5)]
    c.check("pipelined unknown FCs: exception 01 each, in order",
            [r[0] for r in replies] == [107, 143, 165, 200, 227] and all(r[2][1] == 1 for r in replies),
            str(replies))
    s.close()

    # A PLC that stops reading its replies: disconnected and counted.
    lazy = socket.socket()
    lazy.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    lazy.connect(("127.0.0.1", p.port))
    req = mbap(1, read_pdu(3, 0, 125))
    dropped = False
    lazy.settimeout(0.5)
    try:
        for i in range(20000):
            lazy.sendall(req)
    except OSError:
        dropped = True
    time.sleep(0.3)
    r = diag(p.port)
    c.check("non-reading PLC disconnected and counted (register 32)", r[DIAG_SLOW] >= 1, f"sent-error {dropped}")
    lazy.close()

    # The cap: max_clients = 4 (the poller is one of them). A new connection is
    # not refused: it evicts the oldest connection that has never completed a
    # request, then (when all have) the one idle longest.
    # Each from its own address, so the per-address limit plays no part.
    time.sleep(0.2)
    silent = [connect(p.port, src=a) for a in ("127.0.0.2", "127.0.0.3")]
    time.sleep(0.05)
    talker = connect(p.port, src="127.0.0.4")
    raw_read(talker, 0, 1)
    time.sleep(0.1)
    fifth = connect(p.port, src="127.0.0.5")
    c.check("a fifth PLC evicts the oldest silent connection", closed_by_peer(silent[0], 1.0))
    c.check("... and is served", raw_read(fifth, 0, 1, tid=5) is not None)
    c.check("... and the younger silent one stays", not closed_by_peer(silent[1], 0.3))
    raw_read(fifth, 0, 1, tid=6)
    sixth = connect(p.port, src="127.0.0.6")
    c.check("a sixth evicts the last silent one", closed_by_peer(silent[1], 1.0))
    raw_read(sixth, 0, 1, tid=7)
    time.sleep(0.3)
    raw_read(fifth, 0, 1, tid=8)
    raw_read(sixth, 0, 1, tid=9)
    seventh = connect(p.port, src="127.0.0.7")  # all have completed requests now: the idle longest goes
    c.check("with none silent, the connection idle longest is evicted", closed_by_peer(talker, 1.0))
    for s in [*silent, talker, fifth, sixth, seventh]:
        s.close()
    time.sleep(0.2)
    r = diag(p.port)
    c.check("evictions counted (register 37), none refused (31), clients back to 2 (register 30)",
            r[DIAG_EVICTED] == 3 and r[DIAG_REFUSED] == 0 and r[DIAG_CLIENTS] == 2, str(r[30:40]))

    good.stop = True
    good.join(5)
    c.check("the good PLC was answered throughout", good.error is None and good.n > 100, f"{good.n} {good.error}")
    c.check("the good PLC never waited long", good.worst < 0.5, f"worst {good.worst * 1000:.0f} ms")
finally:
    counters = p.stop()
c.check("probe exited cleanly with counters", counters is not None and p.proc.returncode == 0, str(counters))
print("counters:", counters)
if c.failed:
    print(p.read_log())
c.finish()
