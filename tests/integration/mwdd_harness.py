"""Test harness for mwdd: start the daemon with a config, talk to its display
socket, start mwd-sim. Used by the integration tests in this folder."""
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time

DEFAULT_SCALES = """
[calibration]
accelerometer_scale = [6.103515625e-05, 6.103515625e-05, 6.103515625e-05]   # 1/16384 g per count
magnetometer_scale = [2.5, 2.5, 2.5]                                          # nT per count
"""


class Checks:
    """Collects named checks; prints 'N passed, M failed' at the end."""

    def __init__(self):
        self.passed = 0
        self.failed = 0

    def check(self, name, ok, detail=""):
        if ok:
            self.passed += 1
            print(f"ok   {name}", flush=True)
        else:
            self.failed += 1
            print(f"FAIL {name} {detail}", flush=True)
        return ok

    def finish(self):
        print(f"{self.passed} passed, {self.failed} failed", flush=True)
        sys.exit(1 if self.failed else 0)


class Daemon:
    def __init__(self, mwdd, workdir, config_body, name="mwdd"):
        self.mwdd = mwdd
        self.workdir = workdir
        self.socket = os.path.join(workdir, "display.sock")
        self.state = os.path.join(workdir, "state")
        self.config = os.path.join(workdir, f"{name}.toml")
        self.log = os.path.join(workdir, f"{name}.log")
        body = config_body.format(socket=self.socket, state=self.state)
        if "[plc]" not in body:
            body += "\n[plc]\nport = 0   # any free port: tests run side by side\n"
        with open(self.config, "w") as f:
            f.write(body)
        self.proc = None

    def start(self, wait=10.0):
        self.logf = open(self.log, "ab")
        self.proc = subprocess.Popen([self.mwdd, "--config", self.config], stdout=self.logf, stderr=self.logf)
        deadline = time.time() + wait
        while time.time() < deadline:
            if self.proc.poll() is not None:
                raise RuntimeError(f"mwdd exited with {self.proc.returncode}: {self.read_log()}")
            if os.path.exists(self.socket):
                try:
                    s = socket.socket(socket.AF_UNIX)
                    s.connect(self.socket)
                    s.close()
                    return self
                except OSError:
                    pass
            time.sleep(0.05)
        raise RuntimeError("mwdd did not open its socket: " + self.read_log())

    def stop(self, sig=signal.SIGTERM, timeout=10.0):
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        rc = self.proc.returncode if self.proc else None
        if hasattr(self, "logf"):
            self.logf.close()
        return rc

    def read_log(self):
        try:
            return open(self.log, errors="replace").read()
        except OSError:
            return ""

    def alive(self):
        return self.proc is not None and self.proc.poll() is None


class Client:
    def __init__(self, path, timeout=5.0):
        self.s = socket.socket(socket.AF_UNIX)
        self.s.settimeout(timeout)
        self.s.connect(path)
        self.buf = b""

    def send(self, text):
        self.s.sendall(text.encode() if isinstance(text, str) else text)

    def lines(self, seconds, until=None):
        """Yields parsed objects for `seconds` (or until until(obj) is true)."""
        end = time.time() + seconds
        while time.time() < end:
            while b"\n" in self.buf:
                line, self.buf = self.buf.split(b"\n", 1)
                obj = json.loads(line)
                yield obj
                if until and until(obj):
                    return
            self.s.settimeout(max(0.01, end - time.time()))
            try:
                chunk = self.s.recv(65536)
            except socket.timeout:
                continue
            if not chunk:
                raise ConnectionError("mwdd closed the connection")
            self.buf += chunk

    def first(self, cls, seconds=5.0, pred=None):
        for o in self.lines(seconds):
            if o.get("class") == cls and (pred is None or pred(o)):
                return o
        return None

    def close(self):
        self.s.close()


def free_port():
    """A TCP port free on the loopback now (tests run side by side)."""
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def workdir(prefix):
    return tempfile.mkdtemp(prefix=prefix)


def angle_diff(a, b):
    return (a - b + 180.0) % 360.0 - 180.0


def start_rtu_sim(mwd_sim, workdir, *args):
    link = os.path.join(workdir, "tool.pty")
    log = open(os.path.join(workdir, "mwd-sim.log"), "ab")
    proc = subprocess.Popen([mwd_sim, "rtu", "--pty", link, *args], stdout=log, stderr=log)
    deadline = time.time() + 10
    while time.time() < deadline:
        if os.path.exists(link):
            return proc, link
        if proc.poll() is not None:
            break
        time.sleep(0.05)
    raise RuntimeError("mwd-sim did not create its pty: " + open(os.path.join(workdir, "mwd-sim.log")).read())


def status_of(path, timeout=5.0):
    """One STATUS line from mwdd, on a short connection of its own."""
    s = socket.socket(socket.AF_UNIX)
    s.settimeout(timeout)
    s.connect(path)
    s.sendall(b'{"cmd":"watch","rate_hz":1}\n{"cmd":"status"}\n')
    buf = b""
    deadline = time.time() + timeout
    try:
        while time.time() < deadline:
            chunk = s.recv(65536)
            if not chunk:
                break
            buf += chunk
            lines = buf.split(b"\n")
            buf = lines.pop()
            for line in lines:
                o = json.loads(line)
                if o.get("class") == "STATUS":
                    return o
    finally:
        s.close()
    raise RuntimeError("no STATUS from mwdd")


def cpu_ticks(pid):
    """utime + stime of a process so far, in clock ticks (os.sysconf("SC_CLK_TCK") a second)."""
    f = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return int(f[11]) + int(f[12])


def start_link(kind, mwd_sim, wd, sim_args, can_if="vcan0", poll_rate_hz=100):
    """Starts mwd-sim on a real link: Modbus-RTU on a pty, or CAN on can_if.
    Returns (process, the [link] configuration text for mwdd)."""
    if kind == "rtu":
        proc, pty = start_rtu_sim(mwd_sim, wd, "--baud", "115200", *sim_args)
        return proc, f"""
[link]
kind = "rtu"
[rtu]
device = "{pty}"
baud = 115200
parity = "E"
poll_rate_hz = {poll_rate_hz}
"""
    log = open(os.path.join(wd, "mwd-sim.log"), "ab")
    proc = subprocess.Popen([mwd_sim, "can", "--interface", can_if, "--heartbeat-ms", "200", *sim_args],
                            stdout=log, stderr=log)
    time.sleep(0.5)
    return proc, f"""
[link]
kind = "can"
[can]
interface = "{can_if}"
node_id = 5
poll_rate_hz = {poll_rate_hz}
"""


def set_stand_pose(path, inc, azi, tf, temp_c):
    """Moves mwd-sim's stand (--stand FILE): one line INC AZI TF TEMP_C, replaced whole."""
    with open(path + ".tmp", "w") as f:
        f.write(f"{inc} {azi} {tf} {temp_c}\n")
    os.replace(path + ".tmp", path)


def rtu_temperature_link(pty, poll_rate_hz=50):
    """The [link] and [rtu] tables for mwd-sim on a pty at 115200 8E1, with
    the tool's temperature (register_count 9); [rtu] is left open last."""
    return f"""
[link]
kind = "rtu"
[rtu]
device = "{pty}"
baud = 115200
parity = "E"
poll_rate_hz = {poll_rate_hz}
register_count = 9
"""


def sim_scale_vendor_toml(serial, min_c, max_c, valid_until, made, source):
    """mwd-sim's own scale (16384 counts per g, 0.4 counts per nT) as a vendor's
    forward form, raw = A v + c, for `mwdctl calibrate-tool import`: the inline
    keys' numbers, but in a calibration file with an id."""
    return f"""# a vendor's calibration in the forward form: raw = A v + c
[tool]
serial = "{serial}"
axes = "tool"
reference_c = 25.0
min_c = {min_c}
max_c = {max_c}
valid_until = "{valid_until}"
made = "{made}"
source = "{source}"
[accelerometer]
order = 0
c0 = [0.0, 0.0, 0.0]
a0_x = [16384.0, 0.0, 0.0]
a0_y = [0.0, 16384.0, 0.0]
a0_z = [0.0, 0.0, 16384.0]
[magnetometer]
order = 0
c0 = [0.0, 0.0, 0.0]
a0_x = [0.4, 0.0, 0.0]
a0_y = [0.0, 0.4, 0.0]
a0_z = [0.0, 0.0, 0.4]
"""


def calibration_id_of(path):
    """The id line of a calibration file."""
    return next(line.split('"')[1] for line in open(path) if line.startswith("id = "))
