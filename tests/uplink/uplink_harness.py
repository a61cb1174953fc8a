"""Test harness for mwd-uplink: Debian's mosquitto broker on a free loopback
port with its own configuration (persistence on), mosquitto_sub as the
independent QoS 1 subscriber with a persistent session, and mwd-uplink
itself. mwdd comes from tests/integration/mwdd_harness.py."""
import json
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "integration"))
from mwdd_harness import Checks, Client, Daemon, DEFAULT_SCALES, free_port, workdir  # noqa: E402,F401

MWDD_CONFIG = """
[link]
kind = "sim"
[sim]
scenario = "demo"
rate_hz = 200
rpm = 30
[field]
total_nt = 50000.0
dip_deg = 60.0
[station_survey]
command_window_s = 0.05
[display]
socket = "{socket}"
[state]
directory = "{state}"
""" + DEFAULT_SCALES


def stop_process(proc, sig=signal.SIGTERM, timeout=10):
    """Sends sig and waits; kills what does not stop in time."""
    if proc and proc.poll() is None:
        proc.send_signal(sig)
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def wait_for(pred, seconds, step=0.05):
    end = time.time() + seconds
    while time.time() < end:
        v = pred()
        if v:
            return v
        time.sleep(step)
    return pred()


class Broker:
    """mosquitto on 127.0.0.1:port. persistence and autosave_on_changes make
    what it acknowledged survive its restart (saved on SIGTERM, and after
    every 1000 changes); max_queued_messages 0 lets a
    persistent subscriber's queue hold a whole backlog (docs/uplink.md)."""

    def __init__(self, wd, name="broker", port=None, listener_extra="", conf_extra=""):
        self.wd = wd
        self.port = port or free_port()
        self.dir = os.path.join(wd, name)
        os.makedirs(self.dir, exist_ok=True)
        self.conf = os.path.join(self.dir, "mosquitto.conf")
        self.log = os.path.join(self.dir, "mosquitto.log")
        with open(self.conf, "w") as f:
            # user root: the test's work directory is root's (0700); as
            # root, mosquitto would otherwise drop to user mosquitto and could
            # neither log nor save its persistence there.
            f.write(f"""per_listener_settings false
user root
listener {self.port} 127.0.0.1
{listener_extra}
persistence true
persistence_location {self.dir}/
autosave_on_changes true
autosave_interval 1000
max_queued_messages 0
max_inflight_messages 100
log_dest file {self.log}
log_type error
log_type warning
log_type notice
log_type information
connection_messages true
{conf_extra}
""")
        if "allow_anonymous" not in conf_extra:
            with open(self.conf, "a") as f:
                f.write("allow_anonymous true\n")
        self.proc = None

    def start(self):
        self.proc = subprocess.Popen(["mosquitto", "-c", self.conf], stdout=subprocess.DEVNULL,
                                     stderr=open(os.path.join(self.dir, "stderr.log"), "ab"))
        import socket
        end = time.time() + 10
        while time.time() < end:
            if self.proc.poll() is not None:
                raise RuntimeError("mosquitto exited: " + open(os.path.join(self.dir, "stderr.log")).read())
            try:
                s = socket.create_connection(("127.0.0.1", self.port), timeout=0.5)
                s.close()
                return self
            except OSError:
                time.sleep(0.05)
        raise RuntimeError("mosquitto did not listen on %d" % self.port)

    def stop(self, sig=signal.SIGTERM):
        stop_process(self.proc, sig)

    def restart(self, down_s=0.5):
        self.stop()
        time.sleep(down_s)
        return self.start()


class Subscriber:
    """mosquitto_sub with a persistent session (clean session off) at QoS 1,
    printing topic TAB payload per message to a file."""

    PROBE = "mwd/v1/test-probe/subscriber/probe"

    def __init__(self, wd, port, client_id="centre", topic="mwd/v1/#", extra=(), probe_args=None):
        self.out = os.path.join(wd, client_id + ".txt")
        self.err = os.path.join(wd, client_id + ".err")
        self.port = port
        self.topic = topic
        # %r: 1 for a retained message delivered on subscribing, 0 for one forwarded live.
        self.args = ["mosquitto_sub", "-h", "127.0.0.1", "-p", str(port), "-i", client_id, "-c", "-q", "1",
                     "-t", topic, "-t", self.PROBE, "-F", "%r\t%t\t%p", *extra]
        self.probe_args = probe_args if probe_args is not None else ["-h", "127.0.0.1", "-p", str(port)]
        self.proc = None

    def start(self):
        """Starts mosquitto_sub and returns once it is subscribed: a probe
        message published to it has arrived."""
        self.proc = subprocess.Popen(self.args, stdout=open(self.out, "ab"), stderr=open(self.err, "ab"))
        end = time.time() + 10
        while time.time() < end:
            subprocess.run(["mosquitto_pub", *self.probe_args, "-q", "1", "-t", self.PROBE, "-m", "probe"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            if b"\t" + self.PROBE.encode() + b"\t" in open(self.out, "rb").read():
                return self
            time.sleep(0.1)
        raise RuntimeError("mosquitto_sub did not subscribe: " + open(self.err, errors="replace").read())

    def stop(self):
        if self.proc and self.proc.poll() is None:
            self.proc.terminate()
            self.proc.wait(5)

    def messages(self, with_retain=False):
        """(topic, payload) of every message but the probes, in arrival order;
        with_retain: (retained, topic, payload)."""
        res = []
        try:
            data = open(self.out, "rb").read()
        except OSError:
            return res
        for line in data.split(b"\n"):
            parts = line.split(b"\t", 2)
            if len(parts) != 3 or parts[1] == self.PROBE.encode():
                continue
            retained, topic, payload = parts[0] == b"1", parts[1].decode(), parts[2]
            res.append((retained, topic, payload) if with_retain else (topic, payload))
        return res

    def surveys(self):
        """(log_id, id, survey) of every survey message, in arrival order."""
        out = []
        for topic, payload in self.messages():
            if topic.endswith("/survey"):
                try:
                    o = json.loads(payload)
                except ValueError:
                    continue
                out.append((o["log_id"], o["survey"]["id"], o))
        return out


class Uplink:
    def __init__(self, binary, wd, config_body, name="mwd-uplink"):
        self.binary = binary
        self.config = os.path.join(wd, name + ".toml")
        self.log = os.path.join(wd, name + ".log")
        self.state = os.path.join(wd, name + "-state")
        with open(self.config, "w") as f:
            f.write(config_body.replace("{state}", self.state))
        self.proc = None

    def start(self):
        self.proc = subprocess.Popen([self.binary, "--config", self.config], stdout=open(self.log, "ab"),
                                     stderr=subprocess.STDOUT)
        time.sleep(0.2)
        if self.proc.poll() is not None:
            raise RuntimeError("mwd-uplink exited: " + self.read_log())
        return self

    def stop(self, sig=signal.SIGTERM):
        stop_process(self.proc, sig)

    def alive(self):
        return self.proc is not None and self.proc.poll() is None

    def read_log(self):
        try:
            return open(self.log, errors="replace").read()
        except OSError:
            return ""

    def cursor(self):
        try:
            return json.loads(open(os.path.join(self.state, "cursor.json")).read())
        except (OSError, ValueError):
            return None


def uplink_config(display_socket, port, rig="rig-1", well="well-1", extra="", host="127.0.0.1",
                  reconnect=(0.2, 1.0), broker_extra=""):
    """A test's mwd-uplink.toml: short keep-alive and reconnect delays;
    broker_extra goes into [broker], extra (whole tables) at the end."""
    return f"""
[site]
rig = "{rig}"
well = "{well}"
[broker]
host = "{host}"
port = {port}
keepalive_s = 5
reconnect_min_s = {reconnect[0]}
reconnect_max_s = {reconnect[1]}
{broker_extra}
[display]
socket = "{display_socket}"
[state]
directory = "{{state}}"
{extra}
"""


def take_surveys(client, first_md, count, timeout_each=5.0):
    """Asks mwdd for `count` station surveys (force: the simulated tool
    rotates) and waits for each STATION line; returns the logged ids."""
    ids = []
    for k in range(count):
        client.send(json.dumps({"cmd": "survey", "md_m": first_md + k, "force": True}) + "\n")
        st = client.first("STATION", timeout_each)
        if st and st.get("logged"):
            ids.append(st["survey"]["id"])
    return ids
