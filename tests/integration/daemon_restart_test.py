#!/usr/bin/env python3
"""kill -9 mid-stream and start again: the last saved fit is back. A state
file truncated anywhere never stops mwdd from starting."""
import argparse
import json
import os
import signal
import time

from mwdd_harness import Checks, Client, Daemon, DEFAULT_SCALES, workdir

CONFIG = """
[link]
kind = "sim"
[sim]
scenario = "demo"
rate_hz = 1000
rpm = 30
[reference]
mode = "fixed"
azimuth_deg = 30
[display]
socket = "{socket}"
[state]
directory = "{state}"
min_interval_s = 0
max_interval_s = 1
""" + DEFAULT_SCALES


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    args = ap.parse_args()
    t = Checks()
    wd = workdir("mwdd-restart-")
    d = Daemon(args.mwdd, wd, CONFIG).start()
    c = Client(d.socket)
    fits = [o for o in c.lines(8.0) if o.get("class") == "FIT" and o.get("accepted")]
    os.kill(d.proc.pid, signal.SIGKILL)  # mid-stream, right after the last fit we saw
    d.proc.wait()
    c.close()
    t.check("fits were made before the crash", len(fits) >= 2, str(len(fits)))
    saved = json.loads(open(os.path.join(d.state, "fit.json")).read().split("#crc32=")[0])

    def delta(coeffs, phi):
        import math
        r = math.radians(phi)
        v = coeffs[0] / 2
        for k in range(1, (len(coeffs) - 1) // 2 + 1):
            v += coeffs[2 * k - 1] * math.cos(k * r) + coeffs[2 * k] * math.sin(k * r)
        return v

    last = fits[-1]
    last_coeffs = [last["coefficients"][n] for n in ["a0", "a1", "b1", "a2", "b2", "a3", "b3"]]
    worst = max(abs(delta(saved["fit"]["coefficients"], p) - delta(last_coeffs, p)) for p in range(0, 360, 10))
    # Fits that differ immaterially (< state.material_change_deg, 0.1) are written
    # at most once per max_interval_s: the saved one may be one such step behind.
    t.check("the saved fit is the last accepted one, or immaterially different from it",
            saved["fit"]["id"] == last["fit_id"] or worst < 0.1,
            f'saved {saved["fit"]["id"]} last {last["fit_id"]} max difference {worst:.4f} deg')

    d2 = Daemon(args.mwdd, wd, CONFIG, name="mwdd2").start()
    c = Client(d2.socket)
    st = c.first("STATUS", 5)
    t.check("after kill -9 the restarted daemon has a fit at once", st is not None and st["has_fit"])
    sv = c.first("SURVEY", 5)
    t.check("its first frames are corrected with the restored fit",
            sv is not None and sv.get("fit_id") == saved["fit"]["id"], str(sv and sv.get("fit_id")))
    c.close()
    d2.stop()

    # Truncated state files: mwdd always starts, warns, moves the file aside.
    good = open(os.path.join(d.state, "fit.json"), "rb").read()
    offsets = sorted(set([0, 1, len(good) // 2, len(good) - 12, len(good) - 1] + list(range(0, len(good), len(good) // 8))))
    starts = 0
    for n in offsets:
        open(os.path.join(d.state, "fit.json"), "wb").write(good[:n])
        d3 = Daemon(args.mwdd, wd, CONFIG, name=f"trunc{n}").start()
        c = Client(d3.socket)
        st = c.first("STATUS", 5)
        c.close()
        d3.stop()
        log = d3.read_log()
        if st is not None and not st["has_fit"] and "moved aside" in log:
            starts += 1
    t.check(f"truncated state at {len(offsets)} offsets: starts without a fit and warns each time",
            starts == len(offsets), f"{starts}/{len(offsets)}")
    t.check("the damaged files were kept aside for inspection",
            any(f.startswith("fit.json.corrupt-") for f in os.listdir(d.state)))
    t.finish()


if __name__ == "__main__":
    main()
