#!/usr/bin/env python3
"""A tool calibrated the way a tool shop would, through mwdd's own tools.

mwd-sim plays a tool with its sensors' own errors (--sensor-errors typical:
bias, scale, misalignment, drifting with temperature) on a calibration stand
(--stand: the test plays the stand operator and moves it), sending its
temperature in Modbus register 8. mwdd reads it (register_count 9);
`mwdctl stand-capture` records 14 positions at each of 3 temperatures;
`mwdctl calibrate-tool` fits the calibration; mwdd is restarted with it
([calibration] file). Then:
  - at check attitudes the uncalibrated tool is off by degrees and the
    calibrated one within a tenth or two, against the stand's truth;
  - STATUS names the calibration, SURVEY carries the tool's temperature, and
    a temperature outside the calibrated range raises the QC flag;
  - the surveys mwdd computed live equal `mwdctl calibrate-tool apply` on the
    same raw frames (taken from mwdd's recording with `mwdctl replay
    --output frames`), frame by frame.
"""
import argparse
import csv
import io
import json
import math
import os
import select
import subprocess
import time

from mwdd_harness import (Checks, Client, Daemon, angle_diff, calibration_id_of, rtu_temperature_link, set_stand_pose,
                          start_rtu_sim, status_of, workdir)

TEMPERATURES = [30.0, 90.0, 145.0]
PER_TEMPERATURE = 14


def stand_positions():
    """14 attitudes spread over the sphere (a golden-angle spiral of the
    tool axis, the toolface turning too)."""
    out = []
    for k in range(PER_TEMPERATURE):
        inc = math.degrees(math.acos(1.0 - 2.0 * (k + 0.5) / PER_TEMPERATURE))
        out.append((round(inc, 3), round((k * 137.508) % 360.0, 3), round((k * 97.0 + 15.0) % 360.0, 3)))
    return out


CHECKS = [(35.0, 20.0, 40.0, 50.0), (60.0, 135.0, 200.0, 110.0), (88.0, 250.0, 310.0, 140.0),
          (20.0, 300.0, 90.0, 70.0), (75.0, 75.0, 160.0, 35.0), (50.0, 190.0, 275.0, 125.0)]


class Stand:
    """The stand operator's side of mwd-sim --stand."""

    def __init__(self, path):
        self.path = path

    def set(self, inc, azi, tf, temp):
        set_stand_pose(self.path, inc, azi, tf, temp)


def mwdd_config(pty, calibration=None):
    cal = f'[calibration]\nfile = "{calibration}"\n' if calibration else """[calibration]
accelerometer_scale = [6.103515625e-05, 6.103515625e-05, 6.103515625e-05]
magnetometer_scale = [2.5, 2.5, 2.5]
"""
    return rtu_temperature_link(pty) + """
[display]
socket = "{socket}"
[state]
directory = "{state}"
[record]
flush_interval_s = 0.2
""" + cal


def survey_at(client, stand, attitude, seconds=0.6, settle=0.4):
    """The mean of mwdd's SURVEY lines with the stand at attitude."""
    stand.set(*attitude)
    for _ in client.lines(settle):
        pass
    rows = [o for o in client.lines(seconds) if o.get("class") == "SURVEY" and o.get("valid")]
    if not rows:
        return None
    inc = sum(o["inc"] for o in rows) / len(rows)
    s = sum(math.sin(math.radians(o["azi_raw"]["mag"])) for o in rows)
    c = sum(math.cos(math.radians(o["azi_raw"]["mag"])) for o in rows)
    return {"inc": inc, "azi": math.degrees(math.atan2(s, c)) % 360.0, "last": rows[-1], "n": len(rows)}


def run_capture(mwdctl, socket_path, stand, positions_csv, out_csv, positions, t):
    """Plays the operator of `mwdctl stand-capture`: at each prompt it moves
    the stand to that position (and temperature) and presses Enter."""
    p = subprocess.Popen([mwdctl, "stand-capture", "-o", out_csv, "--positions", positions_csv, "--seconds", "0.4",
                          "--settle", "0.25", "--socket", socket_path],
                         stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    buf = b""
    answered = 0
    deadline = time.time() + 150
    while time.time() < deadline and p.poll() is None:
        r, _, _ = select.select([p.stdout], [], [], 0.5)
        if not r:
            continue
        chunk = os.read(p.stdout.fileno(), 65536)
        if not chunk:
            break
        buf += chunk
        while answered < len(positions) and f"position {answered + 1}/{len(positions)}:".encode() in buf:
            inc, azi, tf, temp = positions[answered]
            stand.set(inc, azi, tf, temp)
            time.sleep(0.05)
            p.stdin.write(b"\n")
            p.stdin.flush()
            answered += 1
    out, err = p.communicate(timeout=30)
    buf += out
    t.check("stand-capture exits 0 after every position", p.returncode == 0 and answered == len(positions),
            f"rc {p.returncode}, {answered} answered: {err.decode()[-500:]} {buf.decode()[-500:]}")
    return buf.decode()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwdctl", required=True)
    ap.add_argument("--mwd-sim", required=True)
    args = ap.parse_args()
    t = Checks()
    wd = workdir("mwdd-stand-")
    stand = Stand(os.path.join(wd, "stand.pose"))
    stand.set(0.0, 0.0, 0.0, 25.0)
    sim, pty = start_rtu_sim(args.mwd_sim, wd, "--baud", "115200", "--stand", stand.path, "--sensor-errors", "typical",
                             "--bias", "0,0,0", "--field-nt", "50000", "--dip", "60", "--seed", "11")
    try:
        # ---- the stand run, through an mwdd with the inline (no) calibration
        d = Daemon(args.mwdd, wd, mwdd_config(pty), name="stand").start()
        c = Client(d.socket)
        c.send('{"cmd":"watch","rate_hz":0}\n')
        uncal = [survey_at(c, stand, a) for a in CHECKS]
        worst_uncal = max(abs(angle_diff(u["azi"], a[1])) for u, a in zip(uncal, CHECKS) if u)
        t.check("uncalibrated, the tool's own errors put the azimuth off by degrees", worst_uncal > 1.0,
                f"worst {worst_uncal:.2f} deg")
        positions = [(inc, azi, tf, temp) for temp in TEMPERATURES for inc, azi, tf in stand_positions()]
        pos_csv = os.path.join(wd, "positions.csv")
        with open(pos_csv, "w") as f:
            f.write("inc_deg,azi_deg,tf_deg\n")
            for inc, azi, tf, _ in positions:
                f.write(f"{inc},{azi},{tf}\n")
        stand_csv = os.path.join(wd, "stand.csv")
        started = time.time()
        run_capture(args.mwdctl, d.socket, stand, pos_csv, stand_csv, positions, t)
        print(f"  stand run: {len(positions)} positions in {time.time() - started:.1f} s", flush=True)
        c.close()
        d.stop()
        rows = list(csv.DictReader(open(stand_csv)))
        t.check("STAND.csv has a row per position, at the tool's own temperature",
                len(rows) == len(positions) and
                all(abs(float(r["temp_c"]) - p[3]) < 0.01 for r, p in zip(rows, positions)),
                f"{len(rows)} rows")

        # ---- the calibration
        cal = os.path.join(wd, "tool.cal")
        r = subprocess.run([args.mwdctl, "calibrate-tool", stand_csv, "--reference-field", "50000,60", "--serial",
                            "SIM-TYPICAL-11", "-o", cal], capture_output=True, text=True)
        t.check("calibrate-tool fits the stand run", r.returncode == 0 and os.path.exists(cal),
                r.stdout[-1500:] + r.stderr[-800:])
        cal_id = calibration_id_of(cal) if os.path.exists(cal) else ""

        # ---- mwdd with the calibration
        # Its own state directory, so that its recording is the calibrated run's alone.
        wd2 = os.path.join(wd, "calibrated")
        os.makedirs(wd2)
        d2 = Daemon(args.mwdd, wd2, mwdd_config(pty, cal), name="calibrated").start()
        c2 = Client(d2.socket)
        c2.send('{"cmd":"watch","rate_hz":0}\n')
        live = []
        worst_azi = worst_inc = 0.0
        temps_ok = True
        for a in CHECKS:
            s = survey_at(c2, stand, a)
            if not s:
                worst_azi = 99.0
                continue
            worst_azi = max(worst_azi, abs(angle_diff(s["azi"], a[1])))
            worst_inc = max(worst_inc, abs(s["inc"] - a[0]))
            temps_ok = temps_ok and abs(s["last"]["temp_c"] - a[3]) < 0.006 and \
                not s["last"]["flags"]["calibration_temperature"]
        print(f"  calibrated: worst azimuth error {worst_azi:.3f} deg, inclination {worst_inc:.3f} deg "
              f"(uncalibrated {worst_uncal:.2f} deg)", flush=True)
        t.check("calibrated, the azimuth is within 0.3 deg and the inclination within 0.1 deg of the stand's",
                worst_azi < 0.3 and worst_inc < 0.1, f"azimuth {worst_azi:.3f}, inclination {worst_inc:.3f}")
        t.check("SURVEY carries the tool's temperature, inside the range unflagged", temps_ok)
        st = status_of(d2.socket)
        calst = st.get("calibration", {})
        t.check("STATUS names the calibration file in force and its temperature source",
                calst.get("id") == cal_id and calst.get("source") == "file" and
                calst.get("serial") == "SIM-TYPICAL-11" and calst.get("temperature_source") == "tool",
                json.dumps(calst))
        hot = survey_at(c2, stand, (60.0, 100.0, 30.0, 170.0))
        t.check("170 degC, outside the calibrated range: the QC flag is up",
                hot is not None and hot["last"]["flags"]["calibration_temperature"] is True,
                json.dumps(hot["last"] if hot else None))
        # Every SURVEY of a last stretch, for the comparison with apply.
        stand.set(45.0, 60.0, 120.0, 100.0)
        for o in c2.lines(1.5):
            if o.get("class") == "SURVEY" and o.get("valid"):
                live.append(o)
        c2.close()
        d2.stop()
    finally:
        sim.terminate()
        sim.wait()

    # ---- live equals apply, frame by frame
    recs = sorted(os.path.join(root, f) for root, _, files in os.walk(os.path.join(wd2, "state", "recordings"))
                  for f in files if f.endswith(".mwdrec"))
    frames = subprocess.run([args.mwdctl, "replay", *recs, "--output", "frames"], capture_output=True, text=True)
    t.check("mwdctl replay --output frames gives the raw frames", frames.returncode == 0 and
            frames.stdout.startswith("seq,time,temp_c,gx"), frames.stderr[-500:])
    frames_csv = os.path.join(wd, "frames.csv")
    open(frames_csv, "w").write(frames.stdout)
    applied = subprocess.run([args.mwdctl, "calibrate-tool", "apply", cal, frames_csv], capture_output=True, text=True)
    t.check("calibrate-tool apply reads them", applied.returncode == 0, applied.stderr[-500:])
    raw = list(csv.DictReader(io.StringIO(frames.stdout)))
    out = list(csv.DictReader(io.StringIO("\n".join(l for l in applied.stdout.splitlines() if not l.startswith("#")))))
    by_seq = {int(f["seq"]): o for f, o in zip(raw, out)}
    compared = worst = 0
    for s in live:
        o = by_seq.get(s["seq"])
        if not o or not o["azimuth_deg"]:
            continue
        compared += 1
        worst = max(worst, abs(s["inc"] - float(o["inclination_deg"])),
                    abs(angle_diff(s["azi_raw"]["mag"], float(o["azimuth_deg"]))),
                    abs(angle_diff(s["toolface"], float(o["toolface_deg"]))))
    print(f"  live against apply: {compared} frames, largest difference {worst:.5f} deg", flush=True)
    t.check("the surveys mwdd computed live are apply's, frame by frame (to the lines' rounding)",
            compared >= 50 and worst <= 0.0011, f"{compared} frames, worst {worst}")

    # ---- the recording keeps the calibration: replayed as recorded it is the
    # live run; replayed with the inline keys instead, the run is surveyed again.
    os.rename(cal, cal + ".gone")  # the file is not needed: the recording holds its text
    uncal = os.path.join(wd, "uncalibrated.toml")
    open(uncal, "w").write(mwdd_config(pty).format(socket="/tmp/unused.sock", state=os.path.join(wd, "replay-state")))

    def replay_surveys(*extra):
        r = subprocess.run([args.mwdctl, "replay", *recs, "--output", "lines", "--classes", "survey", *extra],
                           capture_output=True, text=True)
        return r, {o["seq"]: o for o in map(json.loads, r.stdout.splitlines()) if o.get("valid")}
    as_recorded, rec_lines = replay_surveys()
    again, new_lines = replay_surveys("--config", uncal)
    same = sum(1 for s in live if s["seq"] in rec_lines and s == {k: v for k, v in rec_lines[s["seq"]].items()})
    moved = [abs(angle_diff(new_lines[q]["azi_raw"]["mag"], rec_lines[q]["azi_raw"]["mag"]))
             for q in rec_lines if q in new_lines]
    t.check("replayed as recorded (the calibration file gone), the SURVEY lines are the live ones",
            as_recorded.returncode == 0 and same == len(live), f"{same} of {len(live)}: {as_recorded.stderr[-300:]}")
    t.check("replayed with another calibration: the run is surveyed again, and mwdctl says the calibration differs",
            again.returncode == 0 and moved and max(moved) > 0.5 and "calibration (id)" in again.stderr,
            f"largest change {max(moved) if moved else None}: {again.stderr[-400:]}")
    # --set calibration.file names another file: that file is read, not the recorded text.
    other = os.path.join(wd, "order0.cal")
    made = subprocess.run([args.mwdctl, "calibrate-tool", stand_csv, "--reference-field", "50000,60", "--serial",
                           "SIM-TYPICAL-11", "--order", "0", "-o", other], capture_output=True, text=True)
    other_id = calibration_id_of(other) if made.returncode == 0 else "?"
    setf, _ = replay_surveys("--set", f'calibration.file="{other}"')
    t.check("replayed with --set calibration.file: the new file's calibration, and its id among the differences",
            setf.returncode == 0 and f"calibration (id): recorded {cal_id}, now {other_id}" in setf.stderr,
            setf.stderr[-500:])
    t.finish()


if __name__ == "__main__":
    main()
