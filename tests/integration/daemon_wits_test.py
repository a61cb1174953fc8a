#!/usr/bin/env python3
"""WITS0 record 07 from mwdd, parsed by rules written from the WITS0 framing
(&&CRLF, RRIIvalue CRLF lines, !!CRLF), not from mwdd's code; values checked
against the display socket's SURVEY lines."""
import argparse
import re
import socket
import time

from mwdd_harness import Checks, Client, Daemon, DEFAULT_SCALES, angle_diff, free_port, workdir

CONFIG = """
[link]
kind = "sim"
[sim]
scenario = "demo"
rate_hz = 50
rpm = 2
[north]
declination_deg = 7.5
grid_convergence_deg = -1.25
[display]
socket = "{socket}"
[state]
directory = "{state}"
[wits]
enabled = true
port = %d
interval_s = 0.5
north = "%s"
""" + DEFAULT_SCALES

LINE = re.compile(rb"^(\d{2})(\d{2})(-?\d+(?:\.\d+)?)$")


def parse_records(data):
    """Splits a WITS0 byte stream into records: lists of (record, item, value)."""
    records, current, errors = [], None, []
    for raw in data.split(b"\r\n")[:-1]:  # the last piece may be an incomplete line
        if raw == b"&&":
            if current is not None:
                errors.append("&& inside a record")
            current = []
        elif raw == b"!!":
            if current is None:
                errors.append("!! outside a record")
            else:
                records.append(current)
            current = None
        else:
            m = LINE.match(raw)
            if current is None or not m:
                errors.append(f"bad line {raw!r}")
                continue
            current.append((int(m.group(1)), int(m.group(2)), float(m.group(3))))
    return records, errors


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    args = ap.parse_args()
    t = Checks()
    for north in ("true", "grid"):
        port = free_port()
        d = Daemon(args.mwdd, workdir("mwdd-wits-"), CONFIG % (port, north)).start()
        try:
            c = Client(d.socket)
            # With no display client mwdd processes frames in batches of up to
            # 100 ms; let the frames from before this client connected (whose
            # SURVEY lines it never gets) pass before WITS records are compared.
            list(c.lines(0.3))
            edr = socket.create_connection(("127.0.0.1", port), timeout=5)
            surveys = []
            data = b""
            end = time.time() + 3.2
            while time.time() < end:
                for o in c.lines(0.2):
                    if o.get("class") == "SURVEY" and o.get("valid"):
                        surveys.append(o)
                edr.settimeout(0.05)
                try:
                    data += edr.recv(65536)
                except socket.timeout:
                    pass
            edr.close()
            records, errors = parse_records(data)
            t.check(f"[{north}] the stream is well-formed WITS0", not errors, str(errors[:3]))
            t.check(f"[{north}] about two records a second", 4 <= len(records) <= 8, str(len(records)))
            items = [{(r, i): v for r, i, v in rec} for rec in records]
            t.check(f"[{north}] every record is record 07 with items 13-17",
                    all(set(it) == {(7, 13), (7, 14), (7, 15), (7, 16), (7, 17)} for it in items),
                    str([sorted(it) for it in items[:2]]))
            # Match each record to the SURVEY with the closest inclination and toolface.
            ok = True
            for it in items:
                best = min(surveys, key=lambda o: abs(angle_diff(o["gtf"], it[(7, 17)])) + abs(o["inc"] - it[(7, 13)]))
                want15 = best["azi"]["true" if north == "true" else "grid"]
                ok &= abs(angle_diff(best["gtf"], it[(7, 17)])) < 0.02
                ok &= abs(angle_diff(best["azi_raw"]["mag"], it[(7, 14)])) < 0.02
                ok &= abs(angle_diff(want15, it[(7, 15)])) < 0.02
                ok &= abs(angle_diff(best["mtf"], it[(7, 16)])) < 0.02
            t.check(f"[{north}] values equal the display's (0714 magnetic raw, 0715 compensated to {north} north)",
                    ok and bool(items))
            if items:
                it = items[-1]
                offset = angle_diff(it[(7, 15)], it[(7, 14)])
                print(f"   last record: 0714 {it[(7, 14)]:.2f}  0715 {it[(7, 15)]:.2f}  (difference {offset:+.2f})")
        finally:
            d.stop()
    t.finish()


if __name__ == "__main__":
    main()
