#!/usr/bin/env bash
# mwdd's command line: --version, --check-config on the shipped files and on broken ones.
set -u
MWDD=$1; CONFIG_DIR=$2
fail=0; tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
check() { if [ "$2" -eq 0 ]; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
"$MWDD" --version | grep -q '^mwdd [0-9]'; check "--version prints the version" $?
for f in "$CONFIG_DIR"/mwdd.toml "$CONFIG_DIR"/examples/*.toml; do
  "$MWDD" --check-config --config "$f" >/dev/null; check "shipped $(basename "$f") is valid" $?
done
printf '[sweep]\nsectors = 12\nmin_samples = 3\n' >"$tmp/bad.toml"
"$MWDD" --check-config --config "$tmp/bad.toml" 2>"$tmp/err"; rc=$?
[ $rc -ne 0 ]; check "an unknown key fails --check-config (exit $rc)" $?
grep -q "bad.toml:3: sweep.min_samples: unknown key" "$tmp/err"; check "the message names file, line and key" $?
printf '[fit]\norder = 9\n' >"$tmp/range.toml"
"$MWDD" --check-config --config "$tmp/range.toml" 2>"$tmp/err"; [ $? -ne 0 ] && grep -q "range.toml:2: fit.order: must be between 1 and 6, got 9" "$tmp/err"
check "an out-of-range value names key, line and reason" $?
"$MWDD" --check-config --config "$tmp/missing.toml" 2>"$tmp/err"; [ $? -ne 0 ] && [ -s "$tmp/err" ]
check "a missing file is a clear error" $?
# A calibration file: the shipped example passes; one edited into nonsense is caught.
printf '[calibration]\nfile = "%s"\n' "$CONFIG_DIR/tool-calibration.example.cal" >"$tmp/cal.toml"
"$MWDD" --check-config --config "$tmp/cal.toml" >/dev/null; check "a valid calibration file passes --check-config" $?
sed 's/^k0_y = \[.*\]\(.*\)$/k0_y = [0.0, 0.0, 0.0]\1/' "$CONFIG_DIR/tool-calibration.example.cal" >"$tmp/bad.cal"
printf '[calibration]\nfile = "%s"\n' "$tmp/bad.cal" >"$tmp/badcal.toml"
"$MWDD" --check-config --config "$tmp/badcal.toml" 2>"$tmp/err"; [ $? -ne 0 ] &&
  grep -q "badcal.toml:2: calibration.file: is refused: $tmp/bad.cal:.*badly conditioned" "$tmp/err"
check "a calibration file with a singular K fails --check-config, naming both files and the reason" $?
printf '[calibration]\nfile = "%s"\naxes = ["+y", "-x", "+z"]\n' "$CONFIG_DIR/tool-calibration.example.cal" >"$tmp/both.toml"
"$MWDD" --check-config --config "$tmp/both.toml" 2>"$tmp/err"; [ $? -ne 0 ] &&
  grep -q "both.toml:3: calibration.axes: may not be given with \[calibration\] file" "$tmp/err"
check "the axis map beside a calibration file is refused" $?
"$MWDD" --frobnicate 2>/dev/null; [ $? -eq 2 ]; check "an unknown argument exits 2" $?
[ $fail -eq 0 ] && echo "all mwdd command-line checks passed"
exit $fail
