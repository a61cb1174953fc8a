#!/bin/bash
# mwdctl replay on damaged recordings, as a user meets them: a file cut short
# (a power cut while copying), a corrupt block in the middle (a bad sector),
# a newer format version, and a file that is no recording. Each gives an
# error naming the file and the byte offset and exit status 1, and what came
# before the damage (and, for a corrupt block, after it) is still replayed.
set -u
mwdctl=${1:?usage: replay_damage_test.sh MWDCTL RECORDING}
rec=${2:?}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
check() { if [ "$2" -eq 0 ]; then echo "ok   $1"; else echo "FAIL $1"; fails=$((fails + 1)); fi; }

"$mwdctl" replay "$rec" --classes survey >"$tmp/all.out" 2>"$tmp/all.err"
check "the intact recording replays (exit 0)" $?
total=$(wc -l <"$tmp/all.out")

# Block offsets, from the format (docs/recording.md): 20-byte header + JSON, then blocks.
offsets=$(/usr/bin/python3 - "$rec" <<'PY'
import struct, sys
b = open(sys.argv[1], "rb").read()
at = 20 + struct.unpack_from("<I", b, 12)[0]
while at < len(b):
    print(at)
    at += 24 + struct.unpack_from("<I", b, at + 4)[0]
PY
)
set -- $offsets
nblocks=$#
mid_index=$((nblocks / 2))
mid=$(echo "$offsets" | sed -n "$((mid_index + 1))p")

# Cut in the middle of the middle block.
size=$(stat -c %s "$rec")
cut=$((mid + 30))
head -c "$cut" "$rec" >"$tmp/cut.mwdrec"
"$mwdctl" replay "$tmp/cut.mwdrec" --classes survey >"$tmp/cut.out" 2>"$tmp/cut.err"
rc=$?
[ $rc -eq 1 ]; check "a truncated file exits 1" $?
grep -q "$tmp/cut.mwdrec: offset $mid: truncated" "$tmp/cut.err"; check "its error names the file and the cut block's offset" $?
n=$(wc -l <"$tmp/cut.out")
head -n "$n" "$tmp/all.out" | cmp -s - "$tmp/cut.out" && [ "$n" -gt 0 ] && [ "$n" -lt "$total" ]
check "everything before the cut is replayed, as in the intact file ($n of $total lines)" $?

# One corrupt byte in the middle block's payload.
cp "$rec" "$tmp/bad.mwdrec"
printf '\xff' | dd of="$tmp/bad.mwdrec" bs=1 seek=$((mid + 40)) conv=notrunc status=none
"$mwdctl" replay "$tmp/bad.mwdrec" --classes survey >"$tmp/bad.out" 2>"$tmp/bad.err"
[ $? -eq 1 ]; check "a corrupt block exits 1" $?
grep -q "$tmp/bad.mwdrec: offset $mid: block checksum mismatch" "$tmp/bad.err"; check "its error names the file, the offset and the checksum" $?
n=$(wc -l <"$tmp/bad.out")
[ "$n" -gt "$(wc -l <"$tmp/cut.out")" ] && [ "$n" -lt "$total" ]
check "the blocks before and after the corrupt one are replayed ($n of $total lines)" $?

# A newer format version.
cp "$rec" "$tmp/v3.mwdrec"
printf '\x03' | dd of="$tmp/v3.mwdrec" bs=1 seek=8 conv=notrunc status=none
"$mwdctl" replay "$tmp/v3.mwdrec" >/dev/null 2>"$tmp/v3.err"
[ $? -eq 1 ]; check "an unknown version exits 1" $?
grep -q "$tmp/v3.mwdrec: offset 8: recording format version 3 is not supported" "$tmp/v3.err"; check "and says which version" $?

# Not a recording at all.
echo "hello" >"$tmp/not.mwdrec"
"$mwdctl" replay "$tmp/not.mwdrec" >/dev/null 2>"$tmp/not.err"
[ $? -eq 1 ]; check "a file that is not a recording exits 1" $?
grep -q "$tmp/not.mwdrec: offset 0: not an mwdd recording" "$tmp/not.err"; check "and says so, with the file" $?

# A damaged file among good ones: the others are still replayed.
"$mwdctl" replay "$tmp/not.mwdrec" "$rec" --classes survey >"$tmp/mix.out" 2>/dev/null
[ $? -eq 1 ] && cmp -s "$tmp/mix.out" "$tmp/all.out"; check "a bad file does not stop the next one" $?

echo "$((12 - fails)) passed, $fails failed"
[ "$fails" -eq 0 ]
