"""Listening: the server takes the listening socket systemd hands it
(FileDescriptorName=plc, here through systemd-socket-activate --fdname=plc)
instead of binding the configured port; and a configured port that is in
use is retried until it is free, without stopping the server."""
import argparse
import shutil
import socket
import time

from plc_harness import *  # noqa: F401,F403

ap = argparse.ArgumentParser()
ap.add_argument("--probe", required=True)
ap.add_argument("--mwdd", required=True)
ap.add_argument("--mwd-sim")  # given to every PLC test; used by plc_tcp
args = ap.parse_args()
c = Checks()

if not shutil.which("systemd-socket-activate"):
    print("skip: no systemd-socket-activate")
    c.finish()

activated, configured = free_port(), free_port()
p = Probe(args.probe, f"[plc]\nport = {configured}\n",
          wrapper=("systemd-socket-activate", "-l", f"127.0.0.1:{activated}", "--fdname=plc"), port=activated)
try:
    regs = None
    end = time.time() + 10
    while time.time() < end and regs is None:
        try:
            s = connect(activated)
            regs = raw_read(s, 0, 11)
            s.close()
        except (OSError, AssertionError):
            time.sleep(0.1)
    c.check("served on the inherited socket", regs is not None and regs[VERSION] == 1, str(regs))
    line = p.proc.stdout.readline().decode()
    c.check("the probe reports the inherited socket's port", line.strip() == f"PORT {activated}", line)
    try:
        socket.create_connection(("127.0.0.1", configured), timeout=1).close()
        bound = True
    except OSError:
        bound = False
    c.check("the configured port is not bound as well", not bound)
finally:
    p.stop()
c.check("log names the systemd socket", "systemd socket 'plc'" in p.read_log(), p.read_log())

# A port in use: logged, retried every 5 s, served once free.
port = free_port()
blocker = socket.socket()
blocker.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
blocker.bind(("127.0.0.1", port))
blocker.listen(1)
p = Probe(args.probe, f"[plc]\nport = {port}\n")
try:
    c.check("port in use: the server starts anyway, not listening yet", p.port == 0 and p.proc.poll() is None)
    time.sleep(0.3)
    c.check("port in use: logged as an error with the retry", "Address already in use" in p.read_log()
            and "retrying" in p.read_log(), p.read_log())
    blocker.close()
    regs = None
    end = time.time() + 12
    while time.time() < end and regs is None:
        try:
            s = connect(port)
            regs = raw_read(s, 0, 4)
            s.close()
        except (OSError, AssertionError):
            time.sleep(0.2)
    c.check("served once the port is free", regs is not None and regs[VERSION] == 1, str(regs))
finally:
    p.stop()
c.finish()
