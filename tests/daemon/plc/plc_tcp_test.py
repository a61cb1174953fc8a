"""Modbus-TCP read path with independent clients (python3-pymodbus, mbpoll):
live values while the fake tool rotates, FC03 = FC04, exceptions, sentinels,
data-valid ageing, both word orders; and, once the daemon serves the map,
the daemon's registers against its display socket's SURVEY lines."""
import argparse
import os
import re
import subprocess
import time

from plc_harness import *  # noqa: F401,F403
from pymodbus.client import ModbusTcpClient

ap = argparse.ArgumentParser()
ap.add_argument("--probe", required=True)
ap.add_argument("--mwdd", required=True)
ap.add_argument("--mwd-sim", required=True)
args = ap.parse_args()
c = Checks()

CONFIG = """[plc]
bind = "127.0.0.1"
port = 0
data_valid_ms = {valid}
word_order = "{order}"
"""

# --- live values through pymodbus -------------------------------------------------
p = Probe(args.probe, CONFIG.format(valid=500, order="big"))
try:
    m = ModbusTcpClient("127.0.0.1", port=p.port, timeout=3)
    c.check("pymodbus connects", m.connect())
    torn, reads, beats = 0, 0, set()
    t_end = time.time() + 2.0
    while time.time() < t_end:
        rr = m.read_holding_registers(0, 125, slave=1)
        if rr.isError():
            break
        r = rr.registers
        reads += 1
        beats.add(r[HEARTBEAT])
        # The fake frame k has toolface = 6 * azimuth (x100, mod 36000) and the float copies equal the
        # integers: any mix of two frames in one reply breaks these.
        ok = (r[TOOLFACE] == (6 * r[AZI]) % 36000 and round(f32(r, F_AZI) * 100) == r[AZI]
              and round(f32(r, F_TOOLFACE) * 100) == r[TOOLFACE] and r[AZI_RAW] == (r[AZI] - 150) % 36000)
        torn += not ok
    c.check("many block reads", reads > 50, f"{reads}")
    c.check("no torn values in any block", torn == 0, f"{torn} of {reads}")
    c.check("heartbeat advances while the tool rotates", len(beats) > 200, f"{len(beats)} distinct in {reads}")
    r = m.read_holding_registers(0, 125, slave=1).registers
    c.check("status: data valid, fit valid, link up, frame received",
            r[STATUS] == BIT_DATA_VALID | BIT_FIT_VALID | BIT_LINK_UP | BIT_FRAME, hex(r[STATUS]))
    c.check("map version 1", r[VERSION] == 1)
    c.check("data age is small", r[AGE] < 100, f"{r[AGE]} ms")
    c.check("inclination 90.00", r[INC] == 9000 and abs(f32(r, F_INC) - 90.0) < 1e-4)
    c.check("G 1.0000 g, B 50000 nT (nT/10), dip 60.00", r[G] == 10000 and r[B] == 5000 and s16(r[DIP]) == 6000)
    c.check("correction +1.50", s16(r[DELTA]) == 150)
    c.check("fit rms 0.050 (x1000)", r[RMS] == 50)
    r4 = m.read_input_registers(0, 10, slave=1)
    c.check("FC04 serves the same map", not r4.isError() and r4.registers[VERSION] == 1
            and r4.registers[STATUS] == r[STATUS])
    tail = m.read_input_registers(100, MAP_SIZE - 100, slave=1)
    c.check(f"last block 100..{MAP_SIZE - 1} readable", not tail.isError() and len(tail.registers) == MAP_SIZE - 100)

    # Exceptions through pymodbus
    w = m.write_register(10, 5, slave=1)
    c.check("FC06 write refused: exception 01", w.isError() and getattr(w, "exception_code", None) == 1, str(w))
    w = m.write_registers(10, [1, 2], slave=1)
    c.check("FC16 write refused: exception 01", w.isError() and getattr(w, "exception_code", None) == 1, str(w))
    w = m.write_coil(0, True, slave=1)
    c.check("FC05 write refused: exception 01", w.isError() and getattr(w, "exception_code", None) == 1, str(w))
    e = m.read_holding_registers(MAP_SIZE, 1, slave=1)
    c.check("read past the map: exception 02", e.isError() and getattr(e, "exception_code", None) == 2, str(e))
    e = m.read_holding_registers(MAP_SIZE - 14, 20, slave=1)
    c.check("block reaching past the map: exception 02", e.isError() and getattr(e, "exception_code", None) == 2)
    m.close()

    # Raw frames: quantity 0 and 126, FC17, FC0F, unknown FC
    s = connect(p.port)
    for name, pdu, code in [("quantity 0", read_pdu(3, 0, 0), 3), ("quantity 126", read_pdu(4, 0, 126), 3),
                            ("FC17 read/write", bytes([0x17, 0, 0, 0, 1, 0, 0, 0, 1, 2, 0, 0]), 1),
                            ("FC0F write coils", bytes([0x0F, 0, 0, 0, 1, 1, 1]), 1),
                            ("FC16 mask write", bytes([0x16, 0, 0, 0, 0, 0, 0]), 1),
                            ("FC10 write multiple", bytes([0x10, 0, 0, 0, 1, 2, 0, 5]), 1),
                            ("unknown FC 0x41", bytes([0x41, 1, 2, 3]), 1),
                            ("FC03 with a short PDU", bytes([0x03, 0, 0]), 3)]:
        s.sendall(mbap(77, pdu, unit=9))
        tid, unit, reply = recv_reply(s)
        c.check(f"{name}: exception {code:02d}", tid == 77 and unit == 9 and reply == bytes([pdu[0] | 0x80, code]),
                reply.hex())
    regs = raw_read(s, 0, 4)
    c.check("connection still serves after exceptions", regs[VERSION] == 1)
    s.close()

    # mbpoll: another independent client (1-based references unless -0)
    out = subprocess.run(["mbpoll", "-m", "tcp", "-p", str(p.port), "-a", "1", "-0", "-r", str(INC), "-c", "1",
                          "-t", "4", "-1", "127.0.0.1"], capture_output=True, text=True, timeout=20).stdout
    mm = re.search(r"\[10\]:\s+(\d+)", out)
    c.check("mbpoll reads inclination 9000", mm and int(mm.group(1)) == 9000, out[-300:])
    out = subprocess.run(["mbpoll", "-m", "tcp", "-p", str(p.port), "-a", "1", "-0", "-r", str(F_INC), "-c", "1",
                          "-t", "3:float", "-B", "-1", "127.0.0.1"], capture_output=True, text=True, timeout=20).stdout
    mm = re.search(r"\[100\]:\s+([-\d.e+]+)", out)
    c.check("mbpoll reads float inclination 90 (big word order, FC04)", mm and abs(float(mm.group(1)) - 90) < 1e-3,
            out[-300:])
    out = subprocess.run(["mbpoll", "-m", "tcp", "-p", str(p.port), "-a", "1", "-0", "-r", "10", "-c", "1",
                          "-t", "4", "-1", "127.0.0.1", "--", "5"], capture_output=True, text=True, timeout=20)
    c.check("mbpoll write is refused", out.returncode != 0 or "xception" in out.stdout + out.stderr
            or "Illegal function" in out.stdout + out.stderr, (out.stdout + out.stderr)[-300:])

    # Throughput, one client, one request at a time.
    s = connect(p.port)
    n, t0 = 0, time.time()
    while time.time() - t0 < 1.0:
        raw_read(s, 0, 125, tid=n & 0xFFFF)
        n += 1
    print(f"figure: {n / (time.time() - t0):.0f} requests/s (125 registers, one client, lock-step)", flush=True)
    s.close()
finally:
    counters = p.stop()
c.check("probe counted requests and exceptions", counters and counters["requests"] > 50 and counters["exceptions"] >= 13,
        str(counters))

# --- no frame yet: sentinels ---------------------------------------------------------
p = Probe(args.probe, CONFIG.format(valid=500, order="big"), "--first-frame-after-ms", "3000")
try:
    s = connect(p.port)
    r = raw_read(s, 0, 125)
    c.check("no frame: status says no frame, not valid", r[STATUS] & (BIT_FRAME | BIT_DATA_VALID) == 0, hex(r[STATUS]))
    c.check("no frame: age, inclination, azimuth, toolface are 0xFFFF",
            all(r[a] == 0xFFFF for a in (AGE, INC, AZI_RAW, AZI, TOOLFACE, TF_KIND, G, B)))
    c.check("no frame: dip and correction are 0x8000", r[DIP] == 0x8000 and r[DELTA] == 0x8000)
    c.check("no frame: floats are NaN", is_nan(f32(r, F_INC)) and is_nan(f32(r, F_AZI)))
    s.close()
finally:
    p.stop()

# --- frames stop: data valid clears after data_valid_ms -------------------------------
p = Probe(args.probe, CONFIG.format(valid=200, order="little"), "--stop-frames-after-ms", "300")
try:
    s = connect(p.port)
    time.sleep(0.1)
    r = raw_read(s, 0, 125)
    c.check("fresh data valid", r[STATUS] & BIT_DATA_VALID)
    c.check("word_order little: float inclination 90 low word first",
            abs(f32(r, F_INC, big=False) - 90.0) < 1e-4 and r[F_INC] == 0x0000 and r[F_INC + 1] == 0x42B4,
            f"{r[F_INC]:04x} {r[F_INC + 1]:04x}")
    time.sleep(0.8)
    r = raw_read(s, 0, 125)
    c.check("old data: data valid cleared, values kept, age > 200 ms",
            not r[STATUS] & BIT_DATA_VALID and r[STATUS] & BIT_FRAME and r[INC] == 9000 and r[AGE] > 200,
            f"{r[STATUS]:x} age {r[AGE]}")
    s.close()
finally:
    p.stop()

# --- through the daemon, reading mwd-sim over Modbus-RTU while it rotates -------------
from mwdd_harness import DEFAULT_SCALES, start_rtu_sim  # noqa: E402
if True:
    port = free_port()
    wd = workdir("mwdd-plc-")
    sim, pty = start_rtu_sim(args.mwd_sim, wd, "--baud", "115200", "--scenario", "demo", "--rpm", "20")
    d = Daemon(args.mwdd, wd, """
[link]
kind = "rtu"
[rtu]
device = "%s"
baud = 115200
poll_rate_hz = 50
[reference]
mode = "fixed"
azimuth_deg = 30.0
[display]
socket = "{socket}"
[state]
directory = "{state}"
[plc]
port = %d
""" % (pty, port) + DEFAULT_SCALES)
    d.start()
    try:
        cl = Client(d.socket)
        m = ModbusTcpClient("127.0.0.1", port=port, timeout=3)
        m.connect()
        matched, compared, tf_seen = 0, 0, set()
        t_end = time.time() + 8
        for o in cl.lines(8):
            if time.time() > t_end:
                break
            if o.get("class") != "SURVEY" or not o.get("valid"):
                continue
            rr = m.read_holding_registers(0, 125, slave=1)
            if rr.isError():
                continue
            r = rr.registers
            compared += 1
            tf_seen.add(r[TOOLFACE] // 3000)
            # The registers hold the latest frame; the line may be a frame or two older.
            if (abs(r[INC] / 100 - o["inc"]) < 0.5 and abs(angle_diff(r[AZI] / 100, o["azi"]["mag"])) < 3
                    and abs(angle_diff(f32(r, F_AZI_RAW), o["azi_raw"]["mag"])) < 3):
                matched += 1
        c.check("daemon: registers track the SURVEY lines", compared > 20 and matched >= 0.9 * compared,
                f"{matched}/{compared}")
        c.check("daemon: toolface rotates through the registers", len(tf_seen) >= 6, str(sorted(tf_seen)))
        r = m.read_holding_registers(0, 10, slave=1).registers
        c.check("daemon: link up and data valid", r[STATUS] & (BIT_LINK_UP | BIT_DATA_VALID) == BIT_LINK_UP | BIT_DATA_VALID,
                hex(r[STATUS]))
        out = subprocess.run(["mbpoll", "-m", "tcp", "-p", str(port), "-a", "1", "-0", "-r", str(INC), "-c", "1", "-t", "4",
                              "-1", "127.0.0.1"], capture_output=True, text=True, timeout=10).stdout
        mm = re.search(r"\[%d\]:\s+(-?\d+)" % INC, out)
        c.check("daemon: mbpoll reads the live inclination (about 9000)", mm and abs(int(mm.group(1)) - 9000) < 100,
                out[-300:])
        m.close()
        cl.close()
    finally:
        d.stop()
        sim.terminate()
        sim.wait()
c.finish()
