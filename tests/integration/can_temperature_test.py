#!/usr/bin/env python3
"""The tool's temperature over CAN (docs/wire-can.md): mwd-sim sends 8-byte
TPDOs with the temperature split over their 8th bytes
(--temperature-channel); mwdd with [can] temperature = true joins them, and
SURVEY's temp_c follows the stand's temperature; candump sees the bytes as
documented; an mwdd without the key counts the 8-byte TPDOs as bad frames
rather than reading them wrong. Runs on a real vcan interface (natively or in
User-Mode Linux, tests/drivers/can/vcan_run.sh)."""
import argparse
import os
import subprocess
import time

from mwdd_harness import Checks, Client, Daemon, DEFAULT_SCALES, set_stand_pose, status_of, workdir


def set_stand(path, temp):
    set_stand_pose(path, 60, 120, 45, temp)


def config(can_if, temperature):
    return f"""
[link]
kind = "can"
[can]
interface = "{can_if}"
node_id = 5
poll_rate_hz = 20
temperature = {"true" if temperature else "false"}
[display]
socket = "{{socket}}"
[state]
directory = "{{state}}"
""" + DEFAULT_SCALES


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwd-sim", required=True)
    ap.add_argument("--can-if", default="vcan0")
    args = ap.parse_args()
    t = Checks()
    wd = workdir("mwdd-can-temp-")
    pose = os.path.join(wd, "stand.pose")
    set_stand(pose, 87.25)
    log = open(os.path.join(wd, "mwd-sim.log"), "ab")
    sim = subprocess.Popen([args.mwd_sim, "can", "--interface", args.can_if, "--heartbeat-ms", "200",
                            "--temperature-channel", "--stand", pose], stdout=log, stderr=log)
    dump = subprocess.Popen(["candump", "-L", f"{args.can_if},185:7FF,285:7FF"], stdout=subprocess.PIPE, text=True)
    time.sleep(0.5)
    try:
        d = Daemon(args.mwdd, wd, config(args.can_if, True), name="with").start()
        c = Client(d.socket)
        c.send('{"cmd":"watch","rate_hz":0}\n')
        first = c.first("SURVEY", 10.0, lambda o: o.get("valid") and o.get("temp_c") is not None)
        t.check("SURVEY carries the tool's temperature sent over CAN (87.25 degC)",
                first is not None and abs(first["temp_c"] - 87.25) < 1e-9, str(first))
        set_stand(pose, -12.34)
        later = c.first("SURVEY", 5.0, lambda o: o.get("temp_c") is not None and o["temp_c"] < 0)
        t.check("and follows it: -12.34 degC", later is not None and abs(later["temp_c"] + 12.34) < 1e-9, str(later))
        st = status_of(d.socket)
        t.check("no bad frames, no unpaired halves", st["link"]["bad_frames"] == 0 and
                st["link"]["unpaired_dropped"] == 0 and st["calibration"]["temperature_source"] == "tool",
                str(st["link"]))
        c.close()
        d.stop()
        dump.terminate()
        lines = dump.communicate(timeout=5)[0].splitlines()
        # -12.34 degC = -1234 = 0xFB2E: TPDO1's 8th byte 2E, TPDO2's FB.
        t1 = [l.split()[-1] for l in lines if "185#" in l]
        t2 = [l.split()[-1] for l in lines if "285#" in l]
        t.check("candump: 8-byte TPDOs, the temperature's low byte in TPDO1, high in TPDO2",
                any(x.endswith("2E") and len(x.split("#")[1]) == 16 for x in t1) and
                any(x.endswith("FB") and len(x.split("#")[1]) == 16 for x in t2), f"{t1[-2:]} {t2[-2:]}")

        d2 = Daemon(args.mwdd, wd, config(args.can_if, False), name="without").start()
        time.sleep(1.5)
        st = status_of(d2.socket)
        t.check("an mwdd without [can] temperature counts the 8-byte TPDOs as bad frames, delivers none",
                st["link"]["bad_frames"] > 10 and st["frames"] == 0, str(st["link"]) + f" frames {st['frames']}")
        d2.stop()
    finally:
        sim.terminate()
        sim.wait()
        if dump.poll() is None:
            dump.kill()
    t.finish()


if __name__ == "__main__":
    main()
