#!/usr/bin/env python3
"""Small probes for the systemd guest test (guest_test.sh); each prints one line.

    probe.py open PATH                  opened | errno NAME
    probe.py connect HOST PORT [--source ADDR] [--timeout S] [--read]
                                        connected [READ BYTES] | errno NAME | timeout
    probe.py udp HOST PORT              sent | errno NAME (one datagram)
    probe.py listen ADDR PORT           accepts and closes connections until killed
    probe.py modbus HOST PORT [--timeout S]
                                        FC04 read of registers 0..7: "regs R0 ... R7" | errno NAME | timeout
Exit status 0 for opened/connected/regs, 1 otherwise.
"""
import errno
import os
import socket
import struct
import sys
import time


def err_name(e):
    return "errno " + errno.errorcode.get(e.errno, str(e.errno))


def do_open(path):
    try:
        fd = os.open(path, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
    except OSError as e:
        print(err_name(e))
        return 1
    os.close(fd)
    print("opened")
    return 0


def opts(args):
    out = {"--source": None, "--timeout": "3", "--read": None}
    rest = []
    i = 0
    while i < len(args):
        if args[i] == "--read":
            out["--read"] = "1"
        elif args[i] in out:
            out[args[i]] = args[i + 1]
            i += 1
        else:
            rest.append(args[i])
        i += 1
    return rest, out


def connect(host, port, source, timeout):
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.settimeout(timeout)
    if source:
        s.bind((source, 0))
    s.connect((host, port))
    return s


def do_connect(args):
    (host, port), o = opts(args)
    try:
        s = connect(host, int(port), o["--source"], float(o["--timeout"]))
    except socket.timeout:
        print("timeout")
        return 1
    except OSError as e:
        print(err_name(e))
        return 1
    line = "connected"
    if o["--read"]:
        deadline = time.monotonic() + float(o["--timeout"])
        got = b""
        try:
            while not got and time.monotonic() < deadline:
                got = s.recv(4096)
        except OSError:
            pass
        line += " read %d" % len(got)
    s.close()
    print(line)
    return 0


def do_udp(host, port):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.sendto(b"mwdd-guest", (host, int(port)))
    except OSError as e:
        print(err_name(e))
        return 1
    finally:
        s.close()
    print("sent")
    return 0


def do_listen(addr, port):
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    s.bind((addr, int(port)))
    s.listen(16)
    print("listening", flush=True)
    while True:
        c, _ = s.accept()
        c.close()


def do_modbus(args):
    (host, port), o = opts(args)
    timeout = float(o["--timeout"])
    try:
        s = connect(host, int(port), None, timeout)
        # MBAP: transaction 0x4d57, protocol 0, length 6, unit 1; PDU: FC04, address 0, count 8.
        s.sendall(struct.pack(">HHHBBHH", 0x4D57, 0, 6, 1, 4, 0, 8))
        reply = b""
        while len(reply) < 9 + 16:
            chunk = s.recv(256)
            if not chunk:
                break
            reply += chunk
        s.close()
    except socket.timeout:
        print("timeout")
        return 1
    except OSError as e:
        print(err_name(e))
        return 1
    if len(reply) < 9 + 16 or reply[7] != 4 or reply[8] != 16 or reply[0:2] != b"\x4d\x57":
        print("bad reply " + reply.hex())
        return 1
    print("regs " + " ".join(str(v) for v in struct.unpack(">8H", reply[9:25])))
    return 0


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    cmd, args = argv[1], argv[2:]
    if cmd == "open":
        return do_open(args[0])
    if cmd == "connect":
        return do_connect(args)
    if cmd == "udp":
        return do_udp(args[0], args[1])
    if cmd == "listen":
        return do_listen(args[0], args[1])
    if cmd == "modbus":
        return do_modbus(args)
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
