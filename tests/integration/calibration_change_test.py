#!/usr/bin/env python3
"""A saved fit belongs to the calibration it was made under. mwdd with the
inline calibration saves a fit (fit.json names calibration config-...);
restarted with a calibration file it drops that fit, says so in the journal
with both ids, and has no fit until it fits again; the fit it then saves
names the file's id, and a restart with the same file restores it."""
import argparse
import json
import os
import subprocess
import time

from mwdd_harness import (Checks, Client, Daemon, DEFAULT_SCALES, calibration_id_of, sim_scale_vendor_toml, status_of,
                          workdir)

LINK = """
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
"""

VENDOR = sim_scale_vendor_toml("SIM-1", 0.0, 150.0, "2099-12-31", "2026-12-01T00:00:00Z", "mwd-sim's scale")


def saved_calibration(state):
    body = open(os.path.join(state, "fit.json")).read().split("#crc32=")[0]
    return json.loads(body).get("calibration")


def fit_saved(d, want_calibration, seconds=15.0):
    """Waits for an accepted FIT and for fit.json to name want_calibration."""
    c = Client(d.socket)
    fit = c.first("FIT", seconds, lambda o: o.get("accepted"))
    c.close()
    end = time.time() + 5
    while time.time() < end:
        try:
            if saved_calibration(d.state) == want_calibration:
                return fit
        except (OSError, ValueError):
            pass
        time.sleep(0.1)
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwdctl", required=True)
    args = ap.parse_args()
    t = Checks()
    wd = workdir("mwdd-calibration-change-")
    vendor = os.path.join(wd, "vendor.toml")
    open(vendor, "w").write(VENDOR)
    cal = os.path.join(wd, "sim.cal")
    r = subprocess.run([args.mwdctl, "calibrate-tool", "import", vendor, "-o", cal], capture_output=True, text=True)
    t.check("the vendor calibration imports", r.returncode == 0, r.stderr)
    cal_id = calibration_id_of(cal)

    d = Daemon(args.mwdd, wd, LINK + DEFAULT_SCALES, name="inline").start()
    inline_id = status_of(d.socket)["calibration"]["id"]
    shown = subprocess.run([args.mwdctl, "status", "--socket", d.socket], capture_output=True, text=True).stdout
    t.check("mwdctl status names the inline calibration, which needs no temperature",
            f"calibration {inline_id} (mwdd.toml's offset, scale and axes: the same at every temperature)" in shown and
            "assumed" not in shown, shown)
    t.check("with the inline keys, a fit is saved under the inline calibration's id",
            inline_id.startswith("config-") and fit_saved(d, inline_id) is not None, inline_id)
    d.stop()

    with_file = LINK + f'[calibration]\nfile = "{cal}"\n'
    d2 = Daemon(args.mwdd, wd, with_file, name="file").start()
    st = status_of(d2.socket)
    log = d2.read_log()
    t.check("restarted with a calibration file: the saved fit is dropped, the journal names both ids",
            "dropped: it was made under calibration " + inline_id in log and cal_id in log, log[-600:])
    t.check("and mwdd starts without a fit", st["has_fit"] is False and st["calibration"]["id"] == cal_id,
            json.dumps({"has_fit": st["has_fit"], "calibration": st["calibration"]}))
    end = time.time() + 5  # a frame calibrated, so that STATUS says where its temperature came from
    while time.time() < end and status_of(d2.socket)["frames"] == 0:
        time.sleep(0.05)
    shown = subprocess.run([args.mwdctl, "status", "--socket", d2.socket], capture_output=True, text=True).stdout
    t.check("mwdctl status names the calibration file's id, tool, range and validity",
            f"calibration {cal_id} (tool SIM-1, 0..150 degC, valid until 2099-12-31), no temperature from the tool: "
            "25.0 degC assumed" in shown, shown)
    t.check("it fits again, and the fit it saves names the file's calibration", fit_saved(d2, cal_id) is not None,
            str(saved_calibration(d2.state)))
    d2.stop()

    d3 = Daemon(args.mwdd, wd, with_file, name="again").start()
    st = status_of(d3.socket)
    t.check("restarted with the same file: the fit is restored at once",
            st["has_fit"] is True and "restored fit" in d3.read_log(), d3.read_log()[-400:])
    d3.stop()
    t.finish()


if __name__ == "__main__":
    main()
