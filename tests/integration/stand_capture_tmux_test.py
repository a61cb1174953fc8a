#!/usr/bin/env python3
"""`mwdctl stand-capture` in a terminal (tmux, 120x30), typed into as a stand
operator would: positions typed as INC AZI TF, a position where the stand is
bumped during the average is refused ("the tool moved") and measured again
after `r`, an empty line ends the run, and STAND.csv holds what was typed
with the tool's raw counts and temperature. mwd-sim plays the tool on a stand
(--stand), over Modbus-RTU with the temperature register."""
import argparse
import csv
import os
import subprocess
import threading
import time

from mwdd_harness import Checks, Daemon, rtu_temperature_link, set_stand_pose as set_stand, start_rtu_sim, workdir


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwdctl", required=True)
    ap.add_argument("--mwd-sim", required=True)
    args = ap.parse_args()
    t = Checks()
    wd = workdir("mwdd-stand-tmux-")
    pose = os.path.join(wd, "stand.pose")
    set_stand(pose, 90.0, 30.0, 120.0, 60.0)
    sim, pty = start_rtu_sim(args.mwd_sim, wd, "--baud", "115200", "--stand", pose, "--bias", "0,0,0")
    d = Daemon(args.mwdd, wd, rtu_temperature_link(pty) + """
[display]
socket = "{socket}"
[state]
directory = "{state}"
""").start()
    tmux = ["tmux", "-L", f"mwd-stand-{os.getpid()}"]
    out_csv = os.path.join(wd, "STAND.csv")
    capture = os.path.abspath("stand_capture_tmux.txt")
    try:
        subprocess.run(tmux + ["new-session", "-d", "-s", "stand", "-x", "120", "-y", "30",
                               f"{args.mwdctl} stand-capture -o {out_csv} --seconds 1 --settle 0.3 "
                               f"--socket {d.socket}; echo \"[exit $?]\"; sleep 60"], check=True,
                       env={**os.environ, "TERM": os.environ.get("TERM") or "xterm"})

        def pane():
            return subprocess.run(tmux + ["capture-pane", "-p", "-t", "stand"], capture_output=True,
                                  timeout=10).stdout.decode(errors="replace")

        def wait_screen(text, timeout=15.0):
            end = time.time() + timeout
            while time.time() < end:
                s = pane()
                if text in s:
                    return s
                time.sleep(0.1)
            return None

        def keys(*k):
            subprocess.run(tmux + ["send-keys", "-t", "stand", *k], check=True)

        t.check("the first prompt asks for a position", wait_screen("position 1: INC AZI TF [TEMP_C]") is not None,
                pane())
        keys("90 30 120", "Enter")
        t.check("position 1 is measured and recorded at the tool's 60 degC",
                wait_screen("at 60 degC: recorded") is not None, pane())
        wait_screen("position 2:")
        # Position 2: the stand is bumped half-way through the average.
        set_stand(pose, 45.0, 200.0, 10.0, 60.0)
        keys("45 200 10", "Enter")
        bump = threading.Timer(0.8, lambda: set_stand(pose, 47.0, 205.0, 40.0, 60.0))
        bump.start()
        moved = wait_screen("the tool moved")
        t.check("a bump during the average is refused: the tool moved, r or s", moved is not None and
                "r to measure again, s to skip" in moved, pane())
        set_stand(pose, 45.0, 200.0, 10.0, 60.0)
        time.sleep(0.3)
        keys("r", "Enter")
        screen = wait_screen("position 3:")
        t.check("measured again after r, then recorded", screen is not None and screen.count("recorded") >= 2, pane())
        keys("", "Enter")
        done = wait_screen("[exit ")
        t.check("an empty line ends the run: 2 positions, exit 0",
                done is not None and "stand-capture: 2 positions in" in done and "[exit 0]" in done, pane())
        open(capture, "w").write(pane())
        rows = list(csv.DictReader(open(out_csv)))
        t.check("STAND.csv holds the typed attitudes with the tool's temperature",
                [(float(r["inc_deg"]), float(r["azi_deg"]), float(r["tf_deg"])) for r in rows] ==
                [(90.0, 30.0, 120.0), (45.0, 200.0, 10.0)] and all(abs(float(r["temp_c"]) - 60.0) < 0.01 for r in rows),
                str(rows))
        t.check("and the raw counts of a still tool (16384 counts per g)",
                rows and 16000 < (sum(float(rows[0][k]) ** 2 for k in ("gx", "gy", "gz")) ** 0.5) < 16800, str(rows[:1]))
    finally:
        subprocess.run(tmux + ["kill-server"], capture_output=True)
        d.stop()
        sim.terminate()
        sim.wait()
    print(f"  the terminal as the operator saw it: {capture}", flush=True)
    t.finish()


if __name__ == "__main__":
    main()
