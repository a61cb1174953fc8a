# Shared by the command-line test scripts: sourced after their own header.
# Gives $tmp (removed on exit), $fail, check NAME RESULT and
# expect_exit NAME CODE COMMAND... (output in $tmp/out and $tmp/err).
set -u
fail=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
check() { # name, condition result
  if [ "$2" -eq 0 ]; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi
}
expect_exit() { # name, expected code, command...
  local name=$1 want=$2; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local got=$?
  [ "$got" -eq "$want" ]; check "$name (exit $got, want $want)" $?
  [ "$want" -eq 0 ] || { [ -s "$tmp/err" ]; check "$name prints a reason" $?; }
}
