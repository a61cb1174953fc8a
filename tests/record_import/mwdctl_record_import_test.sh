#!/usr/bin/env bash
# mwdctl record-import as a user runs it: the paper's Table 1 (a CSV of counts)
# and a candump -L log written by hand from docs/wire-can.md, each imported and
# replayed with `mwdctl replay --output lines --classes survey`.
# Needs MWDCTL (the binary) and DATA (the project's data folder).
source "$(dirname "$0")/../support/cli_checks.sh"
PY=/usr/bin/python3
T1="$DATA/paper/paper_table1.csv"

# ---- Table 1: counts with |g| about 805 and |h| about 371; this calibration makes them g and nT.
cat >"$tmp/table1.toml" <<'EOF'
[calibration]
accelerometer_scale = [0.0012422360248447205, 0.0012422360248447205, 0.0012422360248447205]  # 1/805 g per count
magnetometer_scale = [134.6, 134.6, 134.6]                                                   # nT per count
EOF

expect_exit "Table 1 import at 1 Hz" 0 "$MWDCTL" record-import --csv "$T1" --rate-hz 1 --config "$tmp/table1.toml" --output "$tmp/t1.mwdrec"
grep -q "paper_table1.csv: 28 lines, 24 data rows, 24 frames written to $tmp/t1.mwdrec (1 block), 0 bad rows skipped" "$tmp/err"
check "Table 1 import: summary counts 24 frames, no bad row" $?

expect_exit "Table 1 replay" 0 "$MWDCTL" replay "$tmp/t1.mwdrec" --output lines --classes survey
cp "$tmp/out" "$tmp/t1.lines"
$PY - "$tmp/t1.lines" "$T1" <<'PY'; check "Table 1 replay: one SURVEY a row, inclination and raw azimuth as the table's counts give, within the table's rounding of alpha'" $?
import csv, json, math, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
rows = list(csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith("#")))
assert len(rows) == 24 and len(lines) == 24, (len(rows), len(lines))
def diff(a, b):
    return abs((a - b + 180) % 360 - 180)
worst = 0.0
for i, (s, r) in enumerate(zip(lines, rows)):
    assert s["class"] == "SURVEY" and s["valid"] is True, s
    assert s["seq"] == i + 1, s
    assert s["time"] == "2025-01-01T00:00:%02d.000000Z" % i, s["time"]
    gx, gy, gz, hx, hy, hz = (float(r[k]) for k in ("gx", "gy", "gz", "hx", "hy", "hz"))
    G = math.sqrt(gx * gx + gy * gy + gz * gz)
    inc = math.degrees(math.atan2(math.hypot(gx, gy), gz))
    az = math.degrees(math.atan2((gx * hy - gy * hx) * G, hz * (gx * gx + gy * gy) - gz * (gx * hx + gy * hy))) % 360
    assert abs(s["inc"] - inc) < 2e-4, (i, s["inc"], inc)
    assert abs(s["inc"] - 90) < 0.3, s["inc"]            # the sweeps were horizontal
    assert diff(s["azi_raw"]["mag"], az) < 2e-4, (i, s["azi_raw"], az)
    d = diff(s["azi_raw"]["mag"], float(r["alpha_raw_deg"]))
    assert d < 2.2, (i, d)                               # tests/core/paper_reproduction_test.cpp
    worst = max(worst, d)
    assert abs(s["g"] - 1) < 0.01, s["g"]
assert abs(worst - 2.13) < 0.01, worst
PY

expect_exit "Table 1 replay summary" 0 "$MWDCTL" replay "$tmp/t1.mwdrec" --output summary
grep -q "(import, mwdd " "$tmp/out"; check "the recording says it is an import" $?
grep -q "link: csv $T1" "$tmp/out"; check "the link names the CSV" $?
grep -q "frames: 24, rejected 0, gaps 0" "$tmp/out"; check "24 frames, no gap" $?

# ---- The same table in g and nT, under other names, with its own time column
# and two bad rows: --columns, --scale-g and --scale-h give the same counts back.
$PY - "$T1" "$tmp/units.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#")))
with open(sys.argv[2], "w") as f:
    f.write("Limb,Ax_g,Ay_g,Az_g,Bx_nT,By_nT,Bz_nT,Elapsed\n")      # line 1
    for i, r in enumerate(rows):                                   # lines 2..25
        g = [int(r[k]) / 805 for k in ("gx", "gy", "gz")]
        h = [int(r[k]) * 134.6 for k in ("hx", "hy", "hz")]
        f.write(",".join([r["limb_deg"]] + ["%.9f" % v for v in g] + ["%.4f" % v for v in h] + [str(i)]) + "\n")
    f.write("0,0.5,x,0.1,100,100,100,24\n")                        # line 26: not a number
    f.write("0,41,0,0,100,100,100,25\n")                           # line 27: 41 g is 33005 counts
PY
expect_exit "units import with --columns" 0 "$MWDCTL" record-import --csv "$tmp/units.csv" --config "$tmp/table1.toml" \
  --columns gx=ax_g,gy=ay_g,gz=az_g,hx=bx_nt,hy=by_nt,hz=bz_nt,t_s=elapsed --scale-g 805 --scale-h 0.00742942050520059 \
  --output "$tmp/units.mwdrec"
grep -q "units.csv:26: column 'Ay_g': 'x' is not a number" "$tmp/err"; check "bad number reported with its line" $?
grep -q "units.csv:27: column 'Ax_g': 41 x 805 = 33005 counts does not fit int16" "$tmp/err"; check "value outside int16 reported with its line" $?
grep -q "24 frames written to $tmp/units.mwdrec (1 block), 2 bad rows skipped" "$tmp/err"; check "units import: 24 frames, 2 bad rows" $?
expect_exit "units replay" 0 "$MWDCTL" replay "$tmp/units.mwdrec" --output lines --classes survey
cmp -s "$tmp/out" "$tmp/t1.lines"; check "units import replays exactly as the counts import" $?

# ---- A candump -L log by hand (docs/wire-can.md, node 5): three samples, the
# master's SYNCs and a heartbeat, one garbage line (line 5), one lone TPDO1 (line 10).
cat >"$tmp/bus.log" <<'EOF'
(1700000000.000000) vcan0 705#05
(1700000000.100000) vcan0 080#
(1700000000.100200) vcan0 185#E80318FC00402A
(1700000000.100400) vcan0 285#39300000C7CF2A
this line is no CAN frame
(1700000000.200000) vcan0 080#
(1700000000.200200) vcan0 185#00C0000000002B
(1700000000.200400) vcan0 285#0000401F401F2B
(1700000000.300000) vcan0 080#
(1700000000.300200) vcan0 185#01000200030007
(1700000000.400000) vcan0 080#
(1700000000.400200) vcan0 185#0000412D412D2C
(1700000000.400400) vcan0 285#1027000010272C
EOF
expect_exit "candump import (default configuration)" 0 "$MWDCTL" record-import --candump "$tmp/bus.log" --output "$tmp/bus.mwdrec"
grep -q "^mwdctl record-import: $tmp/bus.log:5: not a candump -L line" "$tmp/err"; check "garbage line reported as LOG:5" $?
grep -q "bus.log: 13 lines, 3 frames written to $tmp/bus.mwdrec (1 block), 1 unparsed line, 1 unpaired half, 5 other frames skipped" "$tmp/err"
check "candump summary: 13 lines, 3 frames, 1 unparsed, 1 unpaired" $?
expect_exit "candump replay" 0 "$MWDCTL" replay "$tmp/bus.mwdrec" --output lines --classes survey
$PY - "$tmp/out" <<'PY'; check "candump replay: three SURVEY lines with the encoded values and the log's times" $?
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
assert len(lines) == 3, lines
assert [s["seq"] for s in lines] == [1, 2, 3], lines
# Gx 1000, Gy -1000, Gz 16384 counts (16384 a g): atan(sqrt(2) * 1000 / 16384)
assert abs(lines[0]["inc"] - 4.9334) < 1e-4, lines[0]["inc"]
assert abs(lines[0]["azi_raw"]["mag"] - 138.1866) < 1e-4, lines[0]["azi_raw"]
assert lines[0]["time"] == "2023-11-14T22:13:20.100200Z", lines[0]["time"]   # the time of its TPDO1
assert abs(lines[1]["inc"] - 90) < 1e-4 and abs(lines[1]["azi_raw"]["mag"] - 315) < 1e-4, lines[1]
assert abs(lines[2]["inc"] - 45) < 1e-4 and abs(lines[2]["azi_raw"]["mag"] - 305.2644) < 1e-4, lines[2]
assert lines[2]["time"] == "2023-11-14T22:13:20.400200Z", lines[2]["time"]
PY

# ---- The node id comes from the configuration's [can]: node 6 finds none of node 5's frames.
printf '[can]\nnode_id = 6\n' >"$tmp/node6.toml"
expect_exit "candump with node 6: no frame" 1 "$MWDCTL" record-import --candump "$tmp/bus.log" --config "$tmp/node6.toml" --output "$tmp/n6.mwdrec"
grep -q "0 frames written" "$tmp/err"; check "node 6: 0 frames" $?
[ ! -e "$tmp/n6.mwdrec" ]; check "no frame: no file is left" $?

# ---- The tool's temperature in the TPDOs' 8th bytes (docs/wire-can.md) and a
# calibration file: the recording keeps both, so the replay needs no file.
cat >"$tmp/temp-bus.log" <<'EOF'
(1700000000.100200) vcan0 185#E80318FC00402A15
(1700000000.100900) vcan0 285#39300000C7CF2A22
(1700000000.200200) vcan0 185#E80318FC00402B2E
(1700000000.200900) vcan0 285#39300000C7CF2BFB
EOF
cp "$CONFIG_DIR/tool-calibration.example.cal" "$tmp/tool.cal"
printf '[can]\ntemperature = true\n[calibration]\nfile = "%s"\n' "$tmp/tool.cal" >"$tmp/temp.toml"
expect_exit "candump import with the temperature channel and a calibration file" 0 \
  "$MWDCTL" record-import --candump "$tmp/temp-bus.log" --config "$tmp/temp.toml" --output "$tmp/temp.mwdrec"
rm "$tmp/tool.cal"
expect_exit "its replay, the calibration file gone" 0 "$MWDCTL" replay "$tmp/temp.mwdrec" --output lines --classes survey
$PY - "$tmp/out" <<'PY'; check "the temperatures joined from both halves: 87.25 and -12.34 degC" $?
import json, sys
t = [json.loads(l)["temp_c"] for l in open(sys.argv[1])]
assert t == [87.25, -12.34], t
PY
expect_exit "its frames" 0 "$MWDCTL" replay "$tmp/temp.mwdrec" --output frames
grep -q "^1,2023-11-14T22:13:20.100200Z,87.25,1000,-1000,16384," "$tmp/out"; check "replay --output frames: seq, time, temp_c, counts" $?

# ---- Errors.
expect_exit "existing output refused" 2 "$MWDCTL" record-import --candump "$tmp/bus.log" --output "$tmp/bus.mwdrec"
grep -q "bus.mwdrec: exists" "$tmp/err"; check "existing output named" $?
expect_exit "missing input" 2 "$MWDCTL" record-import --csv "$tmp/nope.csv" --rate-hz 1 --output "$tmp/x.mwdrec"
grep -q "nope.csv: cannot open" "$tmp/err"; check "missing input named" $?
expect_exit "CSV without time needs --rate-hz" 2 "$MWDCTL" record-import --csv "$T1" --output "$tmp/x.mwdrec"
grep -q -- "--rate-hz" "$tmp/err"; check "the error asks for --rate-hz" $?
[ ! -e "$tmp/x.mwdrec" ]; check "failed import leaves no file" $?
expect_exit "missing column named" 2 "$MWDCTL" record-import --csv "$tmp/units.csv" --rate-hz 1 --output "$tmp/x.mwdrec"
grep -q "no column 'gx'" "$tmp/err"; check "missing gx named" $?
expect_exit "CSV option with --candump" 2 "$MWDCTL" record-import --candump "$tmp/bus.log" --rate-hz 1 --output "$tmp/x.mwdrec"
expect_exit "no input" 2 "$MWDCTL" record-import --output "$tmp/x.mwdrec"

exit $fail
