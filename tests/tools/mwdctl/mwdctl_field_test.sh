#!/usr/bin/env bash
# mwdctl field as a user runs it: one of NOAA's published WMM2025 test values
# through --json, the validity warning, and exit codes for bad arguments.
# Needs MWDCTL (the binary) and DATA (the project's data folder).
source "$(dirname "$0")/../../support/cli_checks.sh"

# Published row: 2027.5, 100 km, lat -80, lon 240.
expect_exit "published value, JSON" 0 "$MWDCTL" field --lat -80 --lon 240 --height-km 100 --date 2027.5 --json
python3 - "$tmp/out" "$DATA/wmm/wmm2025_test_values.csv" <<'PY'; check "JSON matches the published row within 0.1 nT / 0.01 deg" $?
import csv, json, sys
d = json.load(open(sys.argv[1]))
rows = [r for r in csv.reader(l for l in open(sys.argv[2]) if not l.startswith("#"))]
header, rows = rows[0], rows[1:]
want = dict(zip(header, map(float, next(r for r in rows if r[:4] == ["2027.5", "100", "-80", "240"]))))
assert d["model"] == "WMM-2025" and d["date_in_validity"] is True and d["warning"] is None, d
for key, col, tol in [("north_nt", "x_nt", 0.1), ("east_nt", "y_nt", 0.1), ("down_nt", "z_nt", 0.1),
                      ("horizontal_nt", "h_nt", 0.1), ("total_nt", "f_nt", 0.1),
                      ("dip_deg", "incl_deg", 0.01), ("declination_deg", "decl_deg", 0.01)]:
    assert abs(d[key] - want[col]) <= tol, (key, d[key], want[col])
assert "grid_convergence_deg" not in d
PY

# The same row with the coefficient file read from disk gives the same numbers.
"$MWDCTL" field --lat -80 --lon 240 --height-km 100 --date 2027.5 --json --model "$DATA/wmm/WMM2025.COF" >"$tmp/file.json"
cmp -s "$tmp/out" "$tmp/file.json"; check "--model FILE agrees with the embedded copy" $?

expect_exit "grid convergence" 0 "$MWDCTL" field --lat 57.15 --lon 2.1 --date 2026-07-02 --utm-zone 31N --json
python3 -c "import json,sys; d=json.load(open('$tmp/out')); sys.exit(0 if d['utm_zone']=='31N' and -0.80<d['grid_convergence_deg']<-0.70 and abs(d['decimal_year']-2026.4986)<1e-3 else 1)"
check "convergence west of zone 31's meridian is negative, date is converted" $?

expect_exit "text output" 0 "$MWDCTL" field --lat 80 --lon 0 --date 2025.0
grep -q "total field F *55178.5 nT" "$tmp/out"; check "text shows the total field" $?

expect_exit "date outside the model's life still answers" 0 "$MWDCTL" field --lat 10 --lon 20 --date 2031.0 --json
grep -q "outside WMM-2025's validity" "$tmp/err"; check "warning on stderr" $?
python3 -c "import json,sys; d=json.load(open('$tmp/out')); sys.exit(0 if d['date_in_validity'] is False and 'validity' in d['warning'] else 1)"
check "warning in the JSON document" $?

expect_exit "default date is today" 0 "$MWDCTL" field --lat 10 --lon 20 --json
python3 -c "import json,sys,datetime; d=json.load(open('$tmp/out')); sys.exit(0 if abs(d['decimal_year']-datetime.date.today().year)<1.01 else 1)"
check "today's date is used" $?

expect_exit "missing --lat" 2 "$MWDCTL" field --lon 2
expect_exit "latitude out of range" 2 "$MWDCTL" field --lat 91 --lon 2
expect_exit "not a number" 2 "$MWDCTL" field --lat 5x --lon 2
expect_exit "bad date" 2 "$MWDCTL" field --lat 5 --lon 2 --date 2026-13-01
expect_exit "bad zone" 2 "$MWDCTL" field --lat 5 --lon 2 --utm-zone 0
expect_exit "zone in the other hemisphere" 1 "$MWDCTL" field --lat 5 --lon 2 --utm-zone 31S
expect_exit "unknown option" 2 "$MWDCTL" field --lat 5 --lon 2 --frobnicate
expect_exit "missing model file" 1 "$MWDCTL" field --lat 5 --lon 2 --model "$tmp/none.COF"
exit $fail
