"""The register map as a Modbus-RTU slave, on a pseudo-terminal: raw frames
from a Python master (good reads, writes refused, bad CRC counted and
resynchronised, other slaves' traffic ignored), then python3-pymodbus as an
independent RTU master through a socat pty pair."""
import argparse
import os
import select
import shutil
import struct
import subprocess
import time
import tty

from plc_harness import *  # noqa: F401,F403

ap = argparse.ArgumentParser()
ap.add_argument("--probe", required=True)
ap.add_argument("--mwdd", required=True)
ap.add_argument("--mwd-sim")  # given to every PLC test; used by plc_tcp
args = ap.parse_args()
c = Checks()

master, slave = os.openpty()
tty.setraw(master)
slave_path = os.ttyname(slave)

CONFIG = """[plc]
enabled = false
[plc_rtu]
enabled = true
device = "{dev}"
baud = 19200
parity = "E"
slave_id = 17
"""


def rtu_frame(body):
    return body + crc16(body)


def transact(frame, expect_len=None, timeout=1.0):
    """Writes a frame; returns what comes back within timeout (b'' for nothing)."""
    os.write(master, frame)
    got = b""
    end = time.time() + timeout
    while time.time() < end:
        r, _, _ = select.select([master], [], [], max(0.0, end - time.time()))
        if not r:
            break
        got += os.read(master, 512)
        if expect_len and len(got) >= expect_len:
            break
    return got


p = Probe(args.probe, CONFIG.format(dev=slave_path))
try:
    time.sleep(0.3)
    req = rtu_frame(struct.pack(">BBHH", 17, 3, 0, 26))
    reply = transact(req, 5 + 52)
    ok = len(reply) == 57 and reply[:3] == bytes([17, 3, 52]) and crc16(reply[:-2]) == reply[-2:]
    c.check("FC03 read of 26 registers over RTU", ok, reply.hex())
    if ok:
        regs = struct.unpack(">26H", reply[3:-2])
        c.check("RTU: map version 1, inclination 90.00", regs[VERSION] == 1 and regs[INC] == 9000)
    reply = transact(rtu_frame(struct.pack(">BBHH", 17, 4, F_INC, 2)), 9)
    c.check("FC04 float over RTU", len(reply) == 9 and abs(f32(struct.unpack(">2H", reply[3:7]), 0) - 90) < 1e-4,
            reply.hex())
    reply = transact(rtu_frame(struct.pack(">BBHH", 17, 6, 10, 5)), 5)
    c.check("FC06 over RTU: exception 01", reply == rtu_frame(bytes([17, 0x86, 1])), reply.hex())
    reply = transact(rtu_frame(struct.pack(">BBHH", 17, 3, MAP_SIZE, 1)), 5)
    c.check("read past the map over RTU: exception 02", reply == rtu_frame(bytes([17, 0x83, 2])), reply.hex())
    reply = transact(rtu_frame(struct.pack(">BBHH", 17, 3, 0, 126)), 5)
    c.check("quantity 126 over RTU: exception 03", reply == rtu_frame(bytes([17, 0x83, 3])), reply.hex())
    reply = transact(rtu_frame(bytes([17, 0x41, 1, 2])), 5)
    c.check("unknown FC over RTU: exception 01", reply == rtu_frame(bytes([17, 0xC1, 1])), reply.hex())
    reply = transact(rtu_frame(struct.pack(">BBHH", 5, 3, 0, 1)), None, 0.3)
    c.check("another slave's request is not answered", reply == b"", reply.hex())
    reply = transact(rtu_frame(struct.pack(">BBHH", 0, 3, 0, 1)), None, 0.3)
    c.check("a broadcast is not answered", reply == b"", reply.hex())
    bad = bytearray(req)
    bad[-1] ^= 0xFF
    reply = transact(bytes(bad), None, 0.3)
    c.check("bad CRC: no answer", reply == b"", reply.hex())
    reply = transact(bytes([0x11, 0x03, 0x00]), None, 0.3)  # half a frame, then silence
    req40 = rtu_frame(struct.pack(">BBHH", 17, 3, 0, 40))
    reply = transact(req40, 85)
    c.check("after a bad CRC and a half frame, the next request is answered", len(reply) == 85, reply.hex())
    if len(reply) == 85:
        regs = struct.unpack(">40H", reply[3:-2])
        c.check("bad CRC counted (register 36)", regs[DIAG_CRC] >= 1, str(regs[DIAG_CRC]))
    # Noise burst: still serving afterwards.
    os.write(master, os.urandom(700))
    time.sleep(0.1)
    reply = transact(req, 57)
    c.check("after a noise burst, the next request is answered", len(reply) == 57, reply.hex())
finally:
    counters = p.stop()
c.check("probe counted RTU CRC errors", counters and counters["rtu_crc_errors"] >= 1, str(counters))

# pymodbus as the RTU master, through a socat pty pair.
if not shutil.which("socat"):
    print("skip pymodbus RTU: no socat", flush=True)
else:
    d = tempfile.mkdtemp(prefix="mwd-plc-rtu-")
    a, b = os.path.join(d, "slave"), os.path.join(d, "master")
    socat = subprocess.Popen(["socat", f"pty,raw,echo=0,link={a}", f"pty,raw,echo=0,link={b}"])
    for _ in range(100):
        if os.path.exists(a) and os.path.exists(b):
            break
        time.sleep(0.05)
    # A pty keeps no parity bit and pyserial refuses one there: 8N1 on both ends.
    p = Probe(args.probe, CONFIG.format(dev=a).replace('parity = "E"', 'parity = "N"'))
    try:
        from pymodbus.client import ModbusSerialClient
        m = ModbusSerialClient(port=b, baudrate=19200, parity="N", stopbits=1, bytesize=8, timeout=1)
        c.check("pymodbus RTU connects", m.connect())
        rr = m.read_holding_registers(0, 30, slave=17)
        c.check("pymodbus RTU reads the map", not rr.isError() and rr.registers[VERSION] == 1
                and rr.registers[INC] == 9000, str(rr))
        rr = m.read_input_registers(F_INC, 2, slave=17)
        c.check("pymodbus RTU reads a float", not rr.isError() and abs(f32(rr.registers, 0) - 90) < 1e-4, str(rr))
        beats = set()
        for _ in range(10):
            rr = m.read_holding_registers(0, 2, slave=17)
            if not rr.isError():
                beats.add(rr.registers[HEARTBEAT])
        c.check("pymodbus RTU sees the heartbeat advance", len(beats) >= 5, str(beats))
        w = m.write_register(10, 1, slave=17)
        c.check("pymodbus RTU write refused", w.isError(), str(w))
        m.close()
    finally:
        p.stop()
        socat.terminate()
        socat.wait()
c.finish()
