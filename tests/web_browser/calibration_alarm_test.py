#!/usr/bin/env python3
"""The calibration's QC flags on the rig-floor page, in headless Chromium.

mwd-sim holds the tool on a stand (--stand) and sends its temperature
(Modbus register 8); mwdd reads it with register_count 9 and a calibration
file imported from a vendor's forward form (`mwdctl calibrate-tool import`)
that is valid 20..150 degC and expired on 2026-12-01. The page must:
  1. show no calibration alarm while the tool is at 80 degC... except the
     expiry, which holds whatever the temperature (CALIBRATION EXPIRED, with
     the valid-until day and the calibration's id);
  2. raise CALIBRATION RANGE, with the tool's temperature and the range, when
     the tool reaches 170 degC, and clear it when it is back at 80 degC;
  3. name the calibration and the tool temperature in the status line.
Screenshots of the alarms are kept as test artefacts."""
import argparse
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from web_harness import (Checks, Daemon, Sim, WebServer, page_snapshot, say, set_viewport,  # noqa: E402
                         skip_unless_browser, start_chromium, stop_all, wait_for, workdir)
from mwdd_harness import calibration_id_of, rtu_temperature_link, set_stand_pose, sim_scale_vendor_toml  # noqa: E402  (web_harness put it on the path)

VENDOR = sim_scale_vendor_toml("VND-2203", 20.0, 150.0, "2026-12-01", "2026-06-01T08:00:00Z", "vendor sheet VND-2203")

MWDD_CONFIG = """
[calibration]
file = "{cal}"
[display]
socket = "{{socket}}"
[state]
directory = "{{state}}"
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwd-web", required=True)
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwd-sim", required=True)
    ap.add_argument("--mwdctl", required=True)
    ap.add_argument("--screenshots", required=True)
    args = ap.parse_args()
    skip_unless_browser()
    t = Checks()
    wd = workdir("mwd-web-calibration-")
    shots = os.path.abspath(args.screenshots)
    shutil.rmtree(shots, ignore_errors=True)
    os.makedirs(shots)
    vendor = os.path.join(wd, "vendor.toml")
    open(vendor, "w").write(VENDOR)
    cal = os.path.join(wd, "tool.cal")
    r = subprocess.run([args.mwdctl, "calibrate-tool", "import", vendor, "-o", cal], capture_output=True, text=True)
    if not t.check("the vendor's calibration imports", r.returncode == 0, r.stderr):
        t.finish()
    cal_id = calibration_id_of(cal)
    pose = os.path.join(wd, "stand.pose")
    set_stand_pose(pose, 60.0, 120.0, 45.0, 80.0)

    driver = sim = d = web = None
    try:
        driver = start_chromium()
        sim = Sim(args.mwd_sim, wd, ["--stand", pose, "--bias", "0,0,0"]).start()
        d = Daemon(args.mwdd, wd, rtu_temperature_link(sim.link, 100) + MWDD_CONFIG.format(cal=cal)).start()
        web = WebServer(args.mwd_web, wd, f'[display]\nsocket = "{d.socket}"\n').start()
        set_viewport(driver, 1280, 800)
        driver.get(f"http://127.0.0.1:{web.port}/")
        status_text = lambda: driver.execute_script("return document.getElementById('status-text').textContent")  # noqa
        at80 = wait_for(lambda: (lambda s: s if s["conn"] == "connected" and "calibration-expired" in s["alarms"]
                                 else None)(page_snapshot(driver)), 30)
        t.check("at 80 degC: the expiry alarm, with the valid-until day and the id, and no range alarm",
                at80 is not None and "calibration-temperature" not in at80["alarms"] and
                "valid until 2026-12-01" in at80["alarm_text"] and cal_id in at80["alarm_text"],
                str(at80 and at80["alarm_text"]))
        st = wait_for(lambda: (lambda s: s if "tool 80.0 °C" in s else None)(status_text()), 10)
        t.check("the status line names the calibration and the tool's temperature",
                st is not None and f"calibration {cal_id}" in st, str(status_text()))
        driver.save_screenshot(os.path.join(shots, "calibration-expired.png"))

        say("the tool at 170 degC")
        set_stand_pose(pose, 60.0, 120.0, 45.0, 170.0)
        hot = wait_for(lambda: (lambda s: s if "calibration-temperature" in s["alarms"] else None)(
            page_snapshot(driver)), 10)
        t.check("at 170 degC: CALIBRATION RANGE with the temperature and the calibrated range",
                hot is not None and "tool at 170.0 °C, outside the calibrated 20–150 °C" in hot["alarm_text"],
                str(hot and hot["alarm_text"]))
        driver.save_screenshot(os.path.join(shots, "calibration-range.png"))
        # The terminal view says the same.
        w = subprocess.run([args.mwdctl, "watch", "--socket", d.socket, "--plain", "--duration", "1.5"],
                           capture_output=True, text=True, timeout=20)
        t.check("mwdctl watch: the calibration alarm line",
                "*** CALIBRATION: tool at 170.0 degC, outside the calibrated range 20..150 degC; calibration EXPIRED "
                "(valid until 2026-12-01) ***" in w.stdout, w.stdout[-600:] + w.stderr[-300:])
        set_stand_pose(pose, 60.0, 120.0, 45.0, 80.0)
        back = wait_for(lambda: (lambda s: s if "calibration-temperature" not in s["alarms"] else None)(
            page_snapshot(driver)), 10)
        t.check("back at 80 degC: the range alarm clears, the expiry stays",
                back is not None and "calibration-expired" in back["alarms"], str(back and back["alarms"]))
    finally:
        stop_all(driver, web, d, sim)
    say(f"screenshots in {shots}")
    t.finish()


if __name__ == "__main__":
    main()
