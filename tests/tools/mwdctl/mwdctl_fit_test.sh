#!/usr/bin/env bash
# mwdctl fit as a user runs it: output, JSON document and exit codes.
# Needs MWDCTL (the binary) and DATA (the project's data folder).
source "$(dirname "$0")/../../support/cli_checks.sh"
T1="$DATA/paper/paper_table1.csv"

expect_exit "paper, limb and column" 0 "$MWDCTL" fit "$T1" --angle limb --azimuth column
grep -q "a0=-1.33333 a1=-0.22767 b1=1.16068" "$tmp/out"; check "text shows experiment 1 coefficients" $?
grep -q "after: max 0.745 rms 0.406" "$tmp/out"; check "text shows experiment 2 residual" $?

expect_exit "paper JSON" 0 "$MWDCTL" fit "$T1" --angle limb --azimuth column --json
python3 - "$tmp/out" <<'PY'; check "JSON document has the documented shape and values" $?
import json, sys
d = json.load(open(sys.argv[1]))
g = d["groups"]
assert [x["experiment"] for x in g] == [1, 2], g
e2 = g[1]
assert e2["order"] == 3 and e2["rank"] == 7 and e2["reference_azimuth_deg"] == 30
c = e2["coefficients"]
assert list(c) == ["a0", "a1", "b1", "a2", "b2", "a3", "b3"], list(c)
assert abs(c["a1"] - 17.37975) < 1e-4 and abs(c["b1"] - 10.49898) < 1e-4
assert len(e2["rows"]) == 12
assert set(e2["rows"][0]) == {"angle_deg", "alpha_raw_deg", "delta_deg", "delta_fit_deg", "alpha_corr_deg", "delta_after_deg"}
assert abs(e2["after"]["max_abs_deg"] - 0.745) < 0.002 and abs(e2["before"]["max_abs_deg"] - 25) < 1e-9
PY

expect_exit "defaults (computed toolface and azimuth)" 0 "$MWDCTL" fit "$T1" --json
python3 -c "import json,sys; g=json.load(open('$tmp/out'))['groups'][1]; sys.exit(0 if abs(g['after']['max_abs_deg']-0.425)<0.01 and abs(g['after']['rms_deg']-0.256)<0.01 else 1)"
check "defaults give experiment 2 residual 0.425/0.256" $?

expect_exit "reference option overrides the column" 0 "$MWDCTL" fit "$T1" --reference-azimuth 31 --json
python3 -c "import json,sys; sys.exit(0 if json.load(open('$tmp/out'))['groups'][0]['reference_azimuth_deg']==31 else 1)"
check "reference 31 is used" $?

expect_exit "missing file" 3 "$MWDCTL" fit "$tmp/nope.csv"
printf 'experiment,limb_deg,alpha_raw_deg\n1,0,30\n' >"$tmp/nocol.csv"
expect_exit "missing column" 3 "$MWDCTL" fit "$tmp/nocol.csv"
grep -q "missing column 'gx'" "$tmp/err"; check "missing column is named" $?
sed 's/^1,30,-690/1,30,-6x0/' "$T1" >"$tmp/bad.csv"
expect_exit "malformed number" 3 "$MWDCTL" fit "$tmp/bad.csv"
grep -q "bad.csv:6: column 'gx'" "$tmp/err"; check "malformed number names line and column" $?
head -n 9 "$T1" >"$tmp/few.csv"
expect_exit "too few sectors" 4 "$MWDCTL" fit "$tmp/few.csv" --angle limb --azimuth column
grep -q "distinct angles" "$tmp/err"; check "too few sectors says why" $?
expect_exit "fit against azimuth refused" 4 "$MWDCTL" fit "$T1" --angle azimuth --azimuth column
grep -q "rank 6" "$tmp/err"; check "refusal reports rank 6" $?
expect_exit "bad option value" 2 "$MWDCTL" fit "$T1" --order 9
expect_exit "unknown option" 2 "$MWDCTL" fit "$T1" --frobnicate
expect_exit "unknown command" 2 "$MWDCTL" frobnicate

[ $fail -eq 0 ] && echo "all mwdctl fit checks passed"
exit $fail
