"""Helpers for the PLC register server's integration tests: start
plc_server_probe (or mwdd), raw Modbus-TCP and RTU frames, decoding."""
import math
import os
import select
import socket
import struct
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "integration"))
from mwdd_harness import Checks, Client, Daemon, angle_diff, free_port, workdir  # noqa: E402,F401

# Register addresses (docs/plc-registers.md).
STATUS, HEARTBEAT, AGE, VERSION = 0, 1, 2, 3
INC, AZI_RAW, AZI, TOOLFACE, TF_KIND = 10, 11, 14, 17, 18
G, B, DIP, RMS, DELTA = 21, 22, 23, 24, 25
DIAG_CLIENTS, DIAG_REFUSED, DIAG_SLOW, DIAG_IDLE, DIAG_BAD, DIAG_EXC, DIAG_CRC = 30, 31, 32, 33, 34, 35, 36
DIAG_EVICTED, DIAG_DEADLINE, DIAG_REPLACED = 37, 38, 39
F_INC, F_AZI_RAW, F_AZI, F_TOOLFACE, F_AGE = 100, 102, 108, 114, 132
MAP_SIZE = 140
BIT_DATA_VALID, BIT_FIT_VALID, BIT_FIT_STALE, BIT_LINK_UP = 1, 2, 4, 8
BIT_AZI_UNDEF, BIT_TF_MAG, BIT_FRAME, BIT_REJECTED = 16, 32, 64, 128


class Probe:
    """plc_server_probe with a config; .port is where it listens."""

    def __init__(self, probe, config_text, *args, wrapper=(), port=None):
        self.dir = tempfile.mkdtemp(prefix="mwd-plc-")
        self.config = os.path.join(self.dir, "plc.toml")
        with open(self.config, "w") as f:
            f.write(config_text)
        self.log = open(os.path.join(self.dir, "probe.log"), "wb")
        self.proc = subprocess.Popen([*wrapper, probe, "--config", self.config, *args], stdout=subprocess.PIPE,
                                     stderr=self.log)
        self.port = port
        if port is None:
            line = self.proc.stdout.readline().decode()
            if not line.startswith("PORT "):
                raise RuntimeError("probe did not start: " + line + self.read_log())
            self.port = int(line.split()[1])

    def read_log(self):
        self.log.flush()
        return open(self.log.name, errors="replace").read()

    def stop(self):
        """SIGTERM; returns the counters the probe prints (a dict) or None."""
        import json
        if self.proc.poll() is None:
            self.proc.terminate()
        try:
            out, _ = self.proc.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            out, _ = self.proc.communicate()
        for line in out.decode().splitlines():
            if line.startswith("{"):
                return json.loads(line)
        return None


def mbap(tid, pdu, unit=1, protocol=0, length=None):
    return struct.pack(">HHHB", tid, protocol, len(pdu) + 1 if length is None else length, unit) + pdu


def read_pdu(fc, address, count):
    return struct.pack(">BHH", fc, address, count)


def recv_exact(s, n, timeout=3.0):
    s.settimeout(timeout)
    buf = b""
    while len(buf) < n:
        chunk = s.recv(n - len(buf))
        if not chunk:
            raise ConnectionError("closed")
        buf += chunk
    return buf


def recv_reply(s, timeout=3.0):
    head = recv_exact(s, 7, timeout)
    tid, proto, length, unit = struct.unpack(">HHHB", head)
    return tid, unit, recv_exact(s, length - 1, timeout)


def raw_read(s, address, count, fc=3, tid=1):
    s.sendall(mbap(tid, read_pdu(fc, address, count)))
    rtid, _, pdu = recv_reply(s)
    if rtid != tid:
        raise AssertionError(f"transaction id {rtid} != {tid}")
    if pdu[0] & 0x80:
        raise AssertionError(f"exception {pdu[1]}")
    return list(struct.unpack(f">{pdu[1] // 2}H", pdu[2:]))


def connect(port, timeout=3.0, src=None):
    """A connection to the server on 127.0.0.1, from the loopback address src if given."""
    s = socket.create_connection(("127.0.0.1", port), timeout=timeout, source_address=(src, 0) if src else None)
    s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    return s


def closed_by_peer(s, timeout=3.0):
    """True when the server closes (or resets) the connection within timeout."""
    end = time.time() + timeout
    s.settimeout(0.2)
    while time.time() < end:
        try:
            if s.recv(65536) == b"":
                return True
        except socket.timeout:
            continue
        except OSError:
            return True
    return False


def f32(regs, at, big=True):
    hi, lo = (regs[at], regs[at + 1]) if big else (regs[at + 1], regs[at])
    return struct.unpack(">f", struct.pack(">HH", hi, lo))[0]


def s16(v):
    return v - 65536 if v >= 32768 else v


def crc16(data):
    crc = 0xFFFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ 0xA001 if crc & 1 else crc >> 1
    return struct.pack("<H", crc)


def is_nan(x):
    return isinstance(x, float) and math.isnan(x)
