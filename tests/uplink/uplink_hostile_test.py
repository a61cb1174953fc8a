#!/usr/bin/env python3
"""mwd-uplink against hostile brokers (fake ones, written here): one that
answers CONNECT with garbage, one whose CONNACK's property length runs past its end (Debian's libmosquitto
aborts on it: the worker process is started again), one that closes in the
middle of its CONNACK,
one that accepts and never acknowledges a PUBLISH (but answers PINGREQ, so
only the uplink's own PUBACK timeout notices), one that acknowledges with
MQTT 5 reason code 0x87 (not authorised) and with message ids it was never
sent, and one that acknowledges the first three surveys and then nothing.
mwd-uplink stays up, retries with a growing delay (no flood of log lines),
mwdd is unaffected (its frames keep coming), and the cursor never moves past
a survey the broker did not acknowledge."""
import argparse
import json
import os
import socket
import struct
import threading
import time

from uplink_harness import (MWDD_CONFIG, Checks, Client, Daemon, Uplink, free_port, take_surveys, uplink_config,
                            wait_for, workdir)
from mwdd_harness import status_of


def read_packet(conn):
    head = conn.recv(1)
    if not head:
        return None, None
    mult, length = 1, 0
    for _ in range(4):
        b = conn.recv(1)
        if not b:
            return None, None
        length += (b[0] & 0x7F) * mult
        mult *= 128
        if not b[0] & 0x80:
            break
    body = b""
    while len(body) < length:
        chunk = conn.recv(length - len(body))
        if not chunk:
            return None, None
        body += chunk
    return head[0], body


class FakeBroker(threading.Thread):
    def __init__(self, mode):
        super().__init__(daemon=True)
        self.mode = mode
        self.port = free_port()
        self.sock = socket.socket()
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.sock.bind(("127.0.0.1", self.port))
        self.sock.listen(8)
        self.connections = 0
        self.publishes = 0
        self.acked_ids = []   # survey ids acknowledged with success
        self.stop = False

    def run(self):
        self.sock.settimeout(0.2)
        while not self.stop:
            try:
                conn, _ = self.sock.accept()
            except socket.timeout:
                continue
            self.connections += 1
            threading.Thread(target=self.serve, args=(conn,), daemon=True).start()

    def serve(self, conn):
        conn.settimeout(30)
        try:
            kind, _ = read_packet(conn)
            if kind is None or kind >> 4 != 1:
                return
            if self.mode == "garbage":
                conn.sendall(os.urandom(3) + b"\xff\xff\xff\xff\x7f" + os.urandom(200))
                time.sleep(0.5)
                return
            if self.mode == "bad-properties":
                # A CONNACK whose MQTT 5 property length runs past its end:
                # Debian's libmosquitto 2.0.11 aborts on it (an assertion).
                conn.sendall(b"\x20\x05\x00\x00\x0a\x00\x00")
                time.sleep(0.5)
                return
            if self.mode == "mid-packet":
                conn.sendall(b"\x20\x03\x00")  # a CONNACK cut short
                return
            conn.sendall(b"\x20\x03\x00\x00\x00")  # CONNACK, success, no properties
            while not self.stop:
                kind, body = read_packet(conn)
                if kind is None:
                    return
                t = kind >> 4
                if t == 12:
                    conn.sendall(b"\xd0\x00")  # PINGRESP
                elif t == 3:
                    self.publishes += 1
                    qos = (kind >> 1) & 3
                    tlen = struct.unpack(">H", body[:2])[0]
                    topic = body[2:2 + tlen].decode()
                    if qos == 0:
                        continue
                    mid = body[2 + tlen:4 + tlen]
                    is_survey = topic.endswith("/survey")
                    if self.mode == "never-ack":
                        continue
                    if self.mode == "refuse":
                        if is_survey:
                            conn.sendall(b"\x40\x03" + mid + b"\x87")  # PUBACK, not authorised
                            conn.sendall(b"\x40\x02\x7f\x7f")          # and one for an id never sent
                        else:
                            conn.sendall(b"\x40\x02" + mid)
                        continue
                    if self.mode == "ack-three":
                        if is_survey:
                            if len(self.acked_ids) >= 3:
                                continue
                            props_len_at = 4 + tlen
                            payload = body[props_len_at + 1:]  # property length 0 from libmosquitto
                            self.acked_ids.append(json.loads(payload)["survey"]["id"])
                        conn.sendall(b"\x40\x02" + mid)
        except (OSError, ValueError):
            pass
        finally:
            conn.close()


def config(sock, port, rig):
    # ack_timeout_s 2 s, so that the broker that never acknowledges is noticed within the test.
    return uplink_config(sock, port, rig, "w1", broker_extra="ack_timeout_s = 2.0")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwd-uplink", required=True)
    args = ap.parse_args()
    t = Checks()
    wd = workdir("uplink-hostile-")
    d = Daemon(args.mwdd, wd, MWDD_CONFIG).start()
    c = Client(d.socket)
    c.send('{"cmd":"watch","rate_hz":1}\n')
    ids = take_surveys(c, 700.0, 6)
    t.check("mwdd logged 6 surveys", len(ids) == 6, str(ids))
    modes = ["garbage", "bad-properties", "mid-packet", "never-ack", "refuse", "ack-three"]
    brokers = {m: FakeBroker(m) for m in modes}
    for b in brokers.values():
        b.start()
    ups = {m: Uplink(args.mwd_uplink, wd, config(d.socket, b.port, "rig-" + m), name="up-" + m).start()
           for m, b in brokers.items()}
    frames_before = status_of(d.socket)["frames"]
    time.sleep(7.0)
    st = status_of(d.socket)
    t.check("mwdd unaffected: frames keep coming, its clients counted", st["frames"] > frames_before + 500 and
            d.alive(), f"{frames_before} -> {st['frames']}")
    for m in modes:
        up, b = ups[m], brokers[m]
        log = up.read_log()
        t.check(f"{m}: mwd-uplink stays up", up.alive(), log[-800:])
        cur = (up.cursor() or {}).get("acked_id", 0)
        if m == "ack-three":
            t.check(f"{m}: the cursor is at the last survey the broker acknowledged, no further",
                    b.acked_ids == ids[:3] and cur == ids[2], f"acked {b.acked_ids}, cursor {cur}")
        else:
            t.check(f"{m}: the cursor never moves (nothing was acknowledged)", cur == 0, f"cursor {cur}")
        if m in ("never-ack", "refuse", "ack-three"):
            t.check(f"{m}: surveys were published to it", b.publishes >= len(ids), f"{b.publishes} publishes")
        lines = [l for l in log.splitlines() if ("MQTT broker" in l and ("next attempt" in l or "reconnecting" in l))
                 or "the worker died" in l]
        # 7 s with the delay doubling from 0.2 s to 1 s, or ack_timeout_s 2 s: about 10 attempts at most.
        t.check(f"{m}: retries with a growing delay, not a flood ({len(lines)} lines in 7 s)",
                1 <= len(lines) <= 14 and b.connections <= 14, f"{b.connections} connections\n" + "\n".join(lines[-4:]))
        print(f"  {m}: {b.connections} connections, {b.publishes} publishes; e.g. {lines[-1][3:180] if lines else ''}",
              flush=True)
    t.check("bad-properties: the library's abort is survived: the worker is started again, and says why",
            "the worker died of signal 6" in ups["bad-properties"].read_log() and ups["bad-properties"].alive(),
            ups["bad-properties"].read_log()[-600:])
    t.check("refuse: the not-authorised PUBACK is named in the log",
            "the broker refused a message (reason 135" in ups["refuse"].read_log(), ups["refuse"].read_log()[-600:])
    t.check("never-ack: the missing PUBACK is named in the log",
            "no PUBACK for survey" in ups["never-ack"].read_log(), ups["never-ack"].read_log()[-600:])
    for u in ups.values():
        u.stop()
    for b in brokers.values():
        b.stop = True
    d.stop()
    t.finish()


if __name__ == "__main__":
    main()
