#!/usr/bin/env python3
"""mwdd against mwd-sim's well scenario over Modbus-RTU on a pty: the vector
model from the first sweep, one station survey per still period, each logged
before it is announced, QC in every SURVEY and STATION line, a commanded
survey with its depth sent as WITS 07 with item 0708, `mwdctl surveys`
reading the log, and kill -9 during a burst of surveys losing none that was
acknowledged. A second run with a wrong reference field trips the field QC."""
import argparse
import csv
import io
import json
import os
import re
import signal
import socket
import subprocess
import time

from mwdd_harness import Checks, Client, Daemon, DEFAULT_SCALES, angle_diff, free_port, start_rtu_sim, workdir

# mwd-sim's multi-station (and well) stations: inclination, azimuth.
STATIONS = [(90.0, 30.0), (60.0, 75.0), (30.0, 200.0), (15.0, 300.0), (120.0, 150.0), (89.0, 250.0)]
TRUE_BIAS = (4000.0, 6200.0, 2000.0)
STATION_S, STILL_S = 7.0, 3.0  # rotate 4 s (two turns at 30 rpm), then still 3 s


def config(pty, wits_port, total_nt=50000.0):
    return f"""
[link]
kind = "rtu"
[rtu]
device = "{pty}"
baud = 115200
parity = "E"
poll_rate_hz = 100
[field]
total_nt = {total_nt}
dip_deg = 60.0
[station_survey]
still_time_s = 2.0
[display]
socket = "{{socket}}"
[state]
directory = "{{state}}"
min_interval_s = 0
max_interval_s = 0
[wits]
enabled = true
port = {wits_port}
interval_s = 0.5
""" + DEFAULT_SCALES


def station_of(inc, azi):
    """The scenario station nearest a surveyed inclination (they differ by 15 deg or more)."""
    return min(range(len(STATIONS)), key=lambda i: abs(STATIONS[i][0] - inc))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mwdd", required=True)
    ap.add_argument("--mwdctl", required=True)
    ap.add_argument("--mwd-sim", required=True)
    args = ap.parse_args()
    t = Checks()

    wd = workdir("mwdd-survey-")
    sim, pty = start_rtu_sim(args.mwd_sim, wd, "--baud", "115200", "--scenario", "well", "--rpm", "30",
                             "--station-seconds", str(STATION_S), "--still-seconds", str(STILL_S))
    wits_port = free_port()
    d = Daemon(args.mwdd, wd, config(pty, wits_port)).start()
    wits = socket.create_connection(("127.0.0.1", wits_port), timeout=5)
    wits.setblocking(False)
    c = Client(d.socket)
    # Until the last station's still survey (or a generous time on a loaded machine).
    count = [0]

    def last_still(o):
        if o.get("class") == "STATION" and o["survey"]["trigger"] == "still":
            count[0] += 1
        return count[0] == len(STATIONS)

    lines = list(c.lines(len(STATIONS) * STATION_S + 20.0, until=last_still))

    vectors = [o for o in lines if o.get("class") == "VECTOR"]
    installed = [o for o in vectors if o.get("accepted")]
    t.check("the first sweep gives a vector model", bool(installed), str(vectors[:1]))
    if installed:
        first = installed[0]["solve"]
        err = max(abs(first[k] - v) for k, v in zip(("bias_x", "bias_y", "bias_z"), TRUE_BIAS))
        t.check("its bias is within 50 nT of the simulated one", err <= 50.0, f"{err:.1f} nT: {first}")
        print(f"   first solve: bias ({first['bias_x']}, {first['bias_y']}, {first['bias_z']}) nT, "
              f"azimuth {first['azi']} deg +- {first['azi_sigma']}")

    surveys = [o for o in lines if o.get("class") == "SURVEY" and o.get("valid")]
    with_vec = [o for o in surveys if o.get("azi_vec")]
    t.check("SURVEY lines carry the vector azimuth, the model and QC once the model is in force",
            with_vec and all("qc" in o and "model" in o for o in with_vec), str(surveys[-1:]))
    t.check("QC passes with the right reference field", with_vec and all(o["qc"]["pass"] for o in with_vec[-200:]),
            str([o["qc"] for o in with_vec[-200:] if not o["qc"]["pass"]][:3]))

    stations = [o for o in lines if o.get("class") == "STATION"]
    still = [o for o in stations if o["survey"]["trigger"] == "still"]
    t.check("one still survey per station", len(still) == len(STATIONS),
            f"{len(still)}: {[round(o['survey']['inclination_deg'], 1) for o in still]}")
    t.check("every survey is logged before it is announced", stations and all(o["logged"] for o in stations))
    seen = set()
    worst = 0.0
    for o in still:
        s = o["survey"]
        i = station_of(s["inclination_deg"], s["azimuth_compensated_deg"])
        seen.add(i)
        inc, azi = STATIONS[i]
        e = abs(angle_diff(s["azimuth_compensated_deg"], azi))
        print(f"   survey {s['id']}: I {s['inclination_deg']:.2f} (true {inc}), azi {s['azimuth_compensated_deg']:.3f} "
              f"(true {azi}, raw {s['azimuth_raw_deg']:.2f}), {s['model']}, QC {'ok' if s['qc']['pass'] else 'FAIL'}")
        if inc >= 15.0:
            worst = max(worst, e)
        t.check(f"survey at I {inc:.0f} carries the vector model and passes QC",
                s["model"].startswith("vector") and s["qc"]["pass"], str(s))
    t.check("the surveys cover every station", len(seen) == len(STATIONS), str(sorted(seen)))
    t.check("every station survey's azimuth within 0.5 deg of the truth", worst <= 0.5, f"{worst:.3f} deg")

    # A commanded survey with its measured depth: STATION, then WITS 07 with 0708.
    c.send('{"cmd":"survey","md_m":1234.5}\n')
    ack = c.first("SURVEY_REQUEST", 5.0)
    st = c.first("STATION", 5.0)
    t.check("the survey command is acknowledged", ack is not None and ack.get("md_m") == 1234.5, str(ack))
    t.check("the commanded survey is logged with its depth",
            st is not None and st["logged"] and st["survey"]["trigger"] == "command" and st["survey"]["md_m"] == 1234.5,
            str(st))
    time.sleep(1.0)
    data = b""
    try:
        while True:
            chunk = wits.recv(65536)
            if not chunk:
                break
            data += chunk
    except BlockingIOError:
        pass
    t.check("WITS 07 carries the survey with item 0708 depth", b"\r\n07081234.50\r\n" in data,
            repr(data[-300:]))
    wits.close()

    # The same through mwdctl, as the MWD engineer does it.
    out = subprocess.run([args.mwdctl, "survey", "--socket", d.socket, "--md", "1250", "--json"],
                         capture_output=True, text=True, timeout=30)
    got = None
    try:
        got = json.loads(out.stdout)
    except ValueError:
        pass
    t.check("mwdctl survey --md logs a survey and prints it",
            out.returncode == 0 and got is not None and got["survey"]["md_m"] == 1250.0 and got["logged"],
            out.stdout[-300:] + out.stderr)
    table = subprocess.run([args.mwdctl, "survey", "--socket", d.socket, "--md", "1260"],
                           capture_output=True, text=True, timeout=30)
    t.check("mwdctl survey prints the survey as the surveys table (header and its row, MD 1260)",
            table.returncode == 0 and "UTC time" in table.stdout and " 1260.00 " in table.stdout and
            not table.stdout.lstrip().startswith("{"), table.stdout[-400:] + table.stderr)

    # kill -9 during a burst of surveys: every acknowledged one is in the log.
    for _ in range(30):
        c.send('{"cmd":"survey"}\n')
    acked = []
    deadline = time.time() + 10
    while len(acked) < 8 and time.time() < deadline:
        o = c.first("STATION", 2.0)
        if o and o["logged"]:
            acked.append(o["survey"]["id"])
    os.kill(d.proc.pid, signal.SIGKILL)
    d.proc.wait()
    c.close()
    t.check("surveys were acknowledged during the burst", len(acked) >= 8, str(acked))
    out = subprocess.run([args.mwdctl, "surveys", "--state-dir", d.state, "--csv"], capture_output=True, text=True)
    rows = list(csv.DictReader(io.StringIO(out.stdout))) if out.returncode == 0 else []
    ids = {int(r["id"]) for r in rows}
    t.check("mwdctl surveys lists the log", out.returncode == 0 and len(rows) >= len(still) + 1 + len(acked),
            out.stderr + out.stdout[-500:])
    t.check("no acknowledged survey was lost to kill -9", set(acked) <= ids, f"missing {set(acked) - ids}")
    table = subprocess.run([args.mwdctl, "surveys", "--state-dir", d.state], capture_output=True, text=True)
    t.check("the table lists the commanded survey's depth", table.returncode == 0 and "1234.5" in table.stdout,
            table.stdout[-400:] + table.stderr)

    # Restart on the same state (with a fresh simulated tool on a new pty): the
    # numbering carries on after the last logged survey.
    sim.terminate()
    sim.wait()
    sim, pty2 = start_rtu_sim(args.mwd_sim, wd, "--baud", "115200", "--scenario", "well", "--rpm", "30",
                              "--station-seconds", str(STATION_S), "--still-seconds", str(STILL_S))
    with open(d.config) as f:
        text = f.read()
    with open(d.config, "w") as f:
        f.write(text.replace(pty, pty2))
    d.start()
    c = Client(d.socket)
    c.send('{"cmd":"survey","md_m":1300,"force":true}\n')  # the fresh tool is rotating
    st = c.first("STATION", 5.0)
    t.check("after the restart survey ids carry on", st is not None and st["survey"]["id"] == max(ids) + 1,
            f"{st and st['survey']['id']} after {max(ids) if ids else None}")
    c.close()
    d.stop()
    sim.terminate()
    sim.wait()

    # A wrong reference field (1000 nT too strong) trips the field QC.
    wd = workdir("mwdd-survey-qc-")
    sim, pty = start_rtu_sim(args.mwd_sim, wd, "--baud", "115200", "--scenario", "well", "--rpm", "30",
                             "--station-seconds", str(STATION_S), "--still-seconds", str(STILL_S))
    d = Daemon(args.mwdd, wd, config(pty, free_port(), total_nt=51000.0)).start()
    c = Client(d.socket)
    lines = list(c.lines(3.0))
    # The tool is rotating: a survey now would average the turn, so it is refused ...
    c.send('{"cmd":"survey"}\n')
    refused = c.first("ERROR", 5.0)
    t.check("a survey of a rotating tool is refused, saying why",
            refused is not None and "moving" in refused.get("message", ""), str(refused))
    out = subprocess.run([args.mwdctl, "survey", "--socket", d.socket], capture_output=True, text=True, timeout=30)
    t.check("mwdctl survey says the tool is moving (exit 1)", out.returncode == 1 and "moving" in out.stderr,
            f"{out.returncode} {out.stderr}")
    # ... unless forced, and then QC says what is wrong with it.
    c.send('{"cmd":"survey","force":true}\n')
    st = c.first("STATION", 5.0)
    c.close()
    d.stop()
    sim.terminate()
    sim.wait()
    # Once the vector model is in force (before it, the raw field swings with toolface).
    first_vector = next((i for i, o in enumerate(lines) if o.get("class") == "VECTOR" and o.get("accepted")), None)
    surveys = [o for o in lines[first_vector or 0:] if o.get("class") == "SURVEY" and o.get("valid")]
    t.check("a wrong reference field flags every frame's field QC",
            first_vector is not None and surveys and all(o["flags"]["qc_field"] and not o["qc"]["pass"] for o in surveys),
            str([o for o in surveys if o["qc"]["pass"]][:2]))
    t.check("and the station survey's", st is not None and not st["survey"]["qc"]["pass"]
            and not st["survey"]["qc"]["field"]["pass"], str(st))
    t.finish()


if __name__ == "__main__":
    main()
