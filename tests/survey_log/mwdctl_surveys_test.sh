#!/usr/bin/env bash
# mwdctl surveys as a user runs it: table, CSV, missing/empty/torn/corrupt
# logs (read only, never repaired), the log id of a version-2 log, and exit
# codes.
# Needs MWDCTL (the binary) and SAMPLE (survey_log_sample: writes sample lines).
source "$(dirname "$0")/../support/cli_checks.sh"

mkdir -p "$tmp/state"
"$SAMPLE" 6 >"$tmp/state/surveys.jsonl"; check "sample log written" $?
cp "$tmp/state/surveys.jsonl" "$tmp/good.jsonl"

# The log itself is JSON lines a driller's own tools can read, CRC-32 as zlib's.
python3 - "$tmp/good.jsonl" <<'PY'; check "log lines are JSON with a zlib CRC-32 of the bytes before it" $?
import json, sys, zlib
for raw in open(sys.argv[1], "rb").read().split(b"\n")[:-1]:
    d = json.loads(raw)
    body = raw[:raw.rindex(b'"crc32":')]
    assert d["crc32"] == "%08x" % zlib.crc32(body), (d["crc32"], zlib.crc32(body))
    assert list(d)[-1] == "crc32" and d["format"] == "mwdd-survey" and d["version"] == 2
PY

# Table.
expect_exit "table" 0 "$MWDCTL" surveys --state-dir "$tmp/state"
[ "$(cat "$tmp/err")" = "mwdctl surveys: $tmp/state/surveys.jsonl: log id unknown (format version 1, no header: mwdd adds one when it next opens the log)" ]
check "table: on stderr only the log id line (unknown: a version-1 log)" $?
[ "$(wc -l <"$tmp/out")" -eq 7 ]; check "table: header and 6 rows" $?
head -n 1 "$tmp/out" | grep -q '#.*UTC time.*MD (m).*Inc.*Azi raw.*Azi vec.*Azi comp.*Azi true.*Azi grid.*TVD (m).*N (m).*E (m).*VS (m).*DLS/30m.*TF.*G (g).*B (nT).*Dip.*QC.*model'
check "table: header names every column" $?
grep -Eq '^ +1  2026-07-02 05:56:40 +1009\.46 +12\.51 +31\.24 +29\.86 +30\.07 +31\.51 +30\.89( +-?[0-9]+\.[0-9]{2}){5} +37\.0G +1\.0000 +50124 +67\.12  B \+412nT Dip \+0\.85deg +polynomial \(fit 1\)$' "$tmp/out"
check "table: survey 1 row, failing QC named with its error" $?
grep -Eq '^ +2  .* ok +vector$' "$tmp/out"; check "table: survey 2 passes QC" $?
grep -Eq '^ +3  2026-07-02 06:16:40 +1028\.37 +0\.20( +-){10} +111\.0M ' "$tmp/out"
check "table: undefined azimuth shown as -, so no wellpath either; magnetic toolface" $?
grep -Eq '^ +5  2026-07-02 06:36:40 +- +22\.51 +32\.24 +- +31\.07 ' "$tmp/out"
check "table: unknown MD and no vector azimuth shown as -" $?

# CSV, checked against the log's own JSON.
expect_exit "csv" 0 "$MWDCTL" surveys --state-dir "$tmp/state" --csv
python3 - "$tmp/out" "$tmp/good.jsonl" <<'PY'; check "csv: documented columns, values equal the log's" $?
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
logs = [json.loads(l) for l in open(sys.argv[2])]
want = ("id,utc,utc_ns,trigger,md_m,frames,gx_g,gy_g,gz_g,hx_nt,hy_nt,hz_nt,inclination_deg,azimuth_defined,"
        "azimuth_raw_deg,azimuth_vector_deg,azimuth_compensated_deg,azimuth_true_deg,azimuth_grid_deg,"
        "toolface_deg,toolface_kind,total_gravity_g,total_field_nt,dip_deg,qc_pass,qc_gravity_error_g,"
        "qc_field_error_nt,qc_dip_error_deg,qc_failed,model,fit_id,"
        "tvd_m,north_m,east_m,vs_m,dls_deg_per_30m").split(",")
assert list(rows[0]) == want, list(rows[0])
assert len(rows) == len(logs) == 6
num = lambda s: float("nan") if s == "" else float(s)
same = lambda a, b: (b is None and math.isnan(a)) or (b is not None and abs(a - b) < 1e-9 * max(1, abs(b)))
for r, d in zip(rows, logs):
    assert int(r["id"]) == d["id"] and r["utc"] == d["utc"] and int(r["utc_ns"]) == d["utc_ns"], r
    assert r["trigger"] == d["trigger"] and int(r["frames"]) == d["frames"]
    for k in ["md_m", "inclination_deg", "azimuth_raw_deg", "azimuth_vector_deg", "azimuth_compensated_deg",
              "azimuth_true_deg", "azimuth_grid_deg", "toolface_deg", "total_gravity_g", "total_field_nt", "dip_deg"]:
        assert same(num(r[k]), d[k]), (k, r[k], d[k])
    for i, a in enumerate("xyz"):
        assert same(num(r["g%s_g" % a]), d["g"][i]) and same(num(r["h%s_nt" % a]), d["h"][i])
    assert r["azimuth_defined"] == ("1" if d["azimuth_defined"] else "0")
    assert r["toolface_kind"] == d["toolface_kind"] and r["model"] == d["model"] and int(r["fit_id"]) == d["fit_id"]
    assert r["qc_pass"] == ("1" if d["qc"]["pass"] else "0")
    failed = [n for n in ("gravity", "field", "dip") if d["qc"][n]["checked"] and not d["qc"][n]["pass"]]
    assert r["qc_failed"] == " ".join(failed), (r["qc_failed"], failed)
    c = d["qc"]["field"]
    assert abs(num(r["qc_field_error_nt"]) - (c["value"] - c["reference"])) < 0.006
assert rows[4]["md_m"] == "" and rows[4]["azimuth_vector_deg"] == ""   # survey 5: NaN, empty cells
wellpath = ["tvd_m", "north_m", "east_m", "vs_m", "dls_deg_per_30m"]
assert all(rows[i][k] == "" for i in (2, 4) for k in wellpath)   # survey 3 azimuth undefined, 5 no depth
assert all(rows[i][k] != "" for i in (0, 1, 3, 5) for k in wellpath)
assert 0 < float(rows[0]["tvd_m"]) < float(rows[0]["md_m"])      # from a vertical tie-in at the surface
assert rows[0]["qc_failed"] == "field dip" and rows[0]["qc_field_error_nt"] == "412.00"
PY

# A version-2 log: the header (its CRC as the records', zlib's) then the same
# records. The table's stderr line gives the log id; the CSV is byte for byte
# the version-1 log's, with no log id anywhere.
mkdir -p "$tmp/v2"
python3 - "$tmp/good.jsonl" "$tmp/v2/surveys.jsonl" <<'PY'; check "version-2 log written" $?
import sys, zlib
body = (b'{"format":"mwdd-survey-log","version":2,"log_id":"0f8e6c3a-5b2d-4c1e-9a7f-3d2c1b0a9e8f",'
        b'"created_utc":"2026-07-02T05:00:00.000Z",')
header = body + b'"crc32":"%08x"}\n' % zlib.crc32(body)
open(sys.argv[2], "wb").write(header + open(sys.argv[1], "rb").read())
PY
expect_exit "version-2 table" 0 "$MWDCTL" surveys --state-dir "$tmp/v2"
[ "$(cat "$tmp/err")" = "mwdctl surveys: $tmp/v2/surveys.jsonl: log id 0f8e6c3a-5b2d-4c1e-9a7f-3d2c1b0a9e8f (created 2026-07-02T05:00:00.000Z)" ]
check "version-2 table: the log id on stderr, nothing else" $?
[ "$(wc -l <"$tmp/out")" -eq 7 ]; check "version-2 table: header and 6 rows" $?
"$MWDCTL" surveys --state-dir "$tmp/state" --csv >"$tmp/v1.csv" 2>/dev/null
expect_exit "version-2 csv" 0 "$MWDCTL" surveys --state-dir "$tmp/v2" --csv
cmp -s "$tmp/out" "$tmp/v1.csv"; check "version-2 csv: the same bytes as the version-1 log's" $?
[ ! -s "$tmp/err" ]; check "version-2 csv: nothing on stderr (no log id)" $?
cp "$tmp/v2/surveys.jsonl" "$tmp/v2.before"
sed -i '1s/0f8e6c3a/0f8e6c3b/' "$tmp/v2/surveys.jsonl"
expect_exit "damaged header" 0 "$MWDCTL" surveys --state-dir "$tmp/v2"
grep -q "warning: .*line 1.*header is damaged.*checksum mismatch" "$tmp/err"; check "damaged header: warned about, line 1" $?
grep -q "log id unknown (the log header is damaged)" "$tmp/err"; check "damaged header: the log id unknown" $?
[ "$(wc -l <"$tmp/out")" -eq 7 ]; check "damaged header: the 6 surveys still listed" $?

# --file instead of --state-dir.
expect_exit "--file" 0 "$MWDCTL" surveys --file "$tmp/good.jsonl"
[ "$(wc -l <"$tmp/out")" -eq 7 ]; check "--file lists the same 6 surveys" $?

# Missing and empty logs are not errors.
mkdir -p "$tmp/nowhere"
expect_exit "missing log" 0 "$MWDCTL" surveys --state-dir "$tmp/nowhere"
grep -q "no surveys" "$tmp/err"; check "missing log: 'no surveys' on stderr" $?
[ ! -s "$tmp/out" ]; check "missing log: nothing on stdout" $?
expect_exit "missing state directory" 3 "$MWDCTL" surveys --state-dir "$tmp/no-such-dir"
grep -q "is not a directory" "$tmp/err"; check "missing state directory: says so" $?
mkdir -p "$tmp/empty" && : >"$tmp/empty/surveys.jsonl"
expect_exit "empty log" 0 "$MWDCTL" surveys --state-dir "$tmp/empty"
grep -q "no surveys" "$tmp/err"; check "empty log: 'no surveys' on stderr" $?
expect_exit "empty log, csv" 0 "$MWDCTL" surveys --state-dir "$tmp/empty" --csv
[ "$(wc -l <"$tmp/out")" -eq 1 ] && head -c 6 "$tmp/out" | grep -q '^id,utc'; check "empty log, csv: the header only" $?

# A torn last record: warned about, the rest listed, the file left as it is.
mkdir -p "$tmp/torn"
{ cat "$tmp/good.jsonl"; "$SAMPLE" 1 7 | head -c 300; } >"$tmp/torn/surveys.jsonl"
cp "$tmp/torn/surveys.jsonl" "$tmp/torn.before"
expect_exit "torn log" 0 "$MWDCTL" surveys --state-dir "$tmp/torn"
grep -q "warning: .*torn" "$tmp/err"; check "torn log: warning on stderr" $?
[ "$(wc -l <"$tmp/out")" -eq 7 ]; check "torn log: the 6 complete surveys listed" $?
cmp -s "$tmp/torn/surveys.jsonl" "$tmp/torn.before" && [ "$(ls "$tmp/torn" | wc -l)" -eq 1 ]
check "torn log: file not repaired, nothing moved" $?

# A corrupt record in the middle: skipped with a warning naming the line.
mkdir -p "$tmp/corrupt"
sed '3s/"frames":23/"frames":24/' "$tmp/good.jsonl" >"$tmp/corrupt/surveys.jsonl"
cp "$tmp/corrupt/surveys.jsonl" "$tmp/corrupt.before"
expect_exit "corrupt record" 0 "$MWDCTL" surveys --state-dir "$tmp/corrupt" --csv
grep -q "line 3.*checksum mismatch" "$tmp/err"; check "corrupt record: line and reason on stderr" $?
[ "$(cut -d, -f1 "$tmp/out" | tr '\n' ' ')" = "id 1 2 4 5 6 " ]; check "corrupt record: the other 5 listed" $?
cmp -s "$tmp/corrupt/surveys.jsonl" "$tmp/corrupt.before"; check "corrupt record: file not modified" $?

# A log that exists but cannot be read.
expect_exit "unreadable log (a directory)" 3 "$MWDCTL" surveys --file "$tmp/state"
grep -q "cannot read $tmp/state" "$tmp/err"; check "unreadable log: reason names the path" $?

# Usage.
expect_exit "--help" 0 "$MWDCTL" surveys --help
grep -q "qc_failed" "$tmp/out"; check "--help documents the CSV columns" $?
expect_exit "unknown option" 2 "$MWDCTL" surveys --frobnicate
expect_exit "--state-dir without a value" 2 "$MWDCTL" surveys --state-dir
expect_exit "--state-dir and --file" 2 "$MWDCTL" surveys --state-dir "$tmp/state" --file "$tmp/good.jsonl"
"$MWDCTL" --help | grep -q "^  surveys "; check "mwdctl --help lists surveys" $?
exit $fail
