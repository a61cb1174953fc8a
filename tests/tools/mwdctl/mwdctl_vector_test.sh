#!/usr/bin/env bash
# mwdctl vector as a user runs it: JSON document, weak solutions and exit codes.
# Needs MWDCTL (the binary) and DATA (the project's data folder).
source "$(dirname "$0")/../../support/cli_checks.sh"

# Synthetic sweeps with known truth: R = Rz(A) Ry(I) Rz(phi), field 50000 nT dip 60,
# bias (4000, 6200, 2000) nT, 0.5 mg and 20 nT of seeded noise, 360 frames per sweep.
python3 - "$tmp" <<'PY'
import math, random, sys
rng = random.Random(7)
def rot(I, A, p):
    def rz(a):
        c, s = math.cos(a), math.sin(a); return [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    def ry(a):
        c, s = math.cos(a), math.sin(a); return [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    def mul(x, y): return [[sum(x[i][k] * y[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return mul(mul(rz(math.radians(A)), ry(math.radians(I))), rz(math.radians(p)))
dip = math.radians(60)
b_ned = [50000 * math.cos(dip), 0, 50000 * math.sin(dip)]
bias = [4000, 6200, 2000]
def sweep(out, station, I, A):
    for k in range(360):
        R = rot(I, A, k + 0.37)
        g = [R[2][i] + rng.gauss(0, 5e-4) for i in range(3)]
        h = [sum(R[j][i] * b_ned[j] for j in range(3)) + bias[i] + rng.gauss(0, 20) for i in range(3)]
        out.write(",".join(([] if station is None else [str(station)]) + ["%.6f" % v for v in g] + ["%.3f" % v for v in h]) + "\n")
with open(sys.argv[1] + "/two.csv", "w") as f:
    f.write("station,gx,gy,gz,hx,hy,hz\n"); sweep(f, 1, 90, 90); sweep(f, 2, 60, 30)
with open(sys.argv[1] + "/eastwest.csv", "w") as f:
    f.write("# one sweep, horizontal east-west\ngx,gy,gz,hx,hy,hz\n"); sweep(f, None, 90, 90)
PY

expect_exit "two sweeps, reference given" 0 "$MWDCTL" vector "$tmp/two.csv" --reference-field 50000,60 --json
python3 - "$tmp/out" <<'PY'; check "two sweeps: bias within 50 nT, azimuths, rows" $?
import json, sys
d = json.load(open(sys.argv[1]))
assert list(d) == ["bias", "bias_sigma", "reference_field", "stations", "residual_rms", "weak", "warnings", "rows"], list(d)
assert all(abs(b - t) < 50 for b, t in zip(d["bias"], [4000, 6200, 2000])), d["bias"]
assert d["weak"] is False and d["warnings"] == [], d
s = d["stations"]
assert [x["station"] for x in s] == [1, 2], s
assert abs(s[0]["azimuth_deg"] - 90) < 0.1 and abs(s[1]["azimuth_deg"] - 30) < 0.1, s
assert abs(s[1]["inclination_deg"] - 60) < 0.01 and s[1]["azimuth_sigma_deg"] < 0.05, s
assert len(d["rows"]) == 720 and set(d["rows"][0]) == {"station", "azimuth_raw_deg", "azimuth_corrected_deg"}
worst = max(abs((r["azimuth_corrected_deg"] - (90 if r["station"] == 1 else 30) + 180) % 360 - 180) for r in d["rows"])
assert worst < 0.5, worst
raw = max(abs((r["azimuth_raw_deg"] - (90 if r["station"] == 1 else 30) + 180) % 360 - 180) for r in d["rows"])
assert raw > 5, raw
PY

expect_exit "one east-west sweep is weak" 5 "$MWDCTL" vector "$tmp/eastwest.csv" --reference-field 50000,60 --json
python3 - "$tmp/out" <<'PY'; check "east-west: weak, axial sigma over the limit, no-go named" $?
import json, sys
d = json.load(open(sys.argv[1]))
assert d["weak"] is True
assert d["bias_sigma"][2] is None or d["bias_sigma"][2] > 200, d["bias_sigma"]
assert any("no-go" in w for w in d["warnings"]), d["warnings"]
assert d["stations"][0]["station"] is None
PY
grep -q "weak, do not use the bias" "$tmp/err"; check "weak solution says so on stderr" $?

# The paper's experiment 2 in counts, experiment 1's mean field as the reference.
{ echo "station,gx,gy,gz,hx,hy,hz"; awk -F, '$1 == 2 { print "2," $3 "," $4 "," $5 "," $6 "," $7 "," $8 }' "$DATA/paper/paper_table1.csv"; } >"$tmp/e2.csv"
expect_exit "paper experiment 2" 0 "$MWDCTL" vector "$tmp/e2.csv" --reference-field 371.27,70.23 --json
python3 - "$tmp/out" <<'PY'; check "paper experiment 2: bias (28.9, 45.7, 17.9) counts, azimuth 32.85" $?
import json, sys
d = json.load(open(sys.argv[1]))
assert all(abs(b - t) < 0.5 for b, t in zip(d["bias"], [28.9, 45.7, 17.9])), d["bias"]
assert abs(d["stations"][0]["azimuth_deg"] - 32.85) < 0.1, d["stations"]
assert len(d["rows"]) == 12 and d["rows"][0]["station"] == 2
PY
expect_exit "paper experiment 2, text" 0 "$MWDCTL" vector "$tmp/e2.csv" --reference-field 371.27,70.23
grep -q "^bias (28.9" "$tmp/out"; check "text shows the bias" $?

expect_exit "WMM reference from the site" 5 "$MWDCTL" vector "$tmp/e2.csv" --lat 60 --lon 5 --date 2026.5 --json
grep -q "same units" "$tmp/out"; check "counts against nT is pointed out" $?

printf 'gx,gy,gz,hx,hy\n1,0,0,1,0\n' >"$tmp/nocol.csv"
expect_exit "missing column" 3 "$MWDCTL" vector "$tmp/nocol.csv" --reference-field 50000,60
grep -q "missing column 'hz'" "$tmp/err"; check "missing column is named" $?
sed '3s/^1,[^,]*,/1,0.0x1,/' "$tmp/two.csv" >"$tmp/bad.csv"
expect_exit "malformed number" 3 "$MWDCTL" vector "$tmp/bad.csv" --reference-field 50000,60
grep -q "bad.csv:3: column 'gx'" "$tmp/err"; check "malformed number names line and column" $?
head -n 2 "$tmp/two.csv" >"$tmp/one.csv"
expect_exit "one row is too few" 4 "$MWDCTL" vector "$tmp/one.csv" --reference-field 50000,60
expect_exit "missing file" 3 "$MWDCTL" vector "$tmp/nope.csv" --reference-field 50000,60
expect_exit "no reference" 2 "$MWDCTL" vector "$tmp/two.csv"
expect_exit "bad reference" 2 "$MWDCTL" vector "$tmp/two.csv" --reference-field 50000
expect_exit "both references" 2 "$MWDCTL" vector "$tmp/two.csv" --reference-field 50000,60 --lat 1 --lon 2
expect_exit "lat without lon" 2 "$MWDCTL" vector "$tmp/two.csv" --lat 1
expect_exit "bad date" 2 "$MWDCTL" vector "$tmp/two.csv" --lat 1 --lon 2 --date 2026-13-01
expect_exit "unknown option" 2 "$MWDCTL" vector "$tmp/two.csv" --frobnicate
exit $fail
