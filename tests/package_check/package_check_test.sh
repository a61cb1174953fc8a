#!/usr/bin/env bash
# The package-list check's two halves, without building a tree:
#  - requirements.py finds the imports (dotted, `from`, in heredocs and
#    `python3 -c`) and the programs of a small fake checkout, and leaves out
#    its own modules, guarded imports, shell functions, builtins and prose;
#  - probe_tree.py names what is missing (a module, a dependency of a module,
#    a program, a path) and passes what is there;
#  - on this checkout, the requirements include the ones that once broke a
#    fresh machine (pymodbus.client) and the real peers the tests run.
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
expect() { # name, command...: the command must succeed
  local name=$1; shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; failures=$((failures + 1)); fi
}
finish() { echo "$failures failed"; [ "$failures" -eq 0 ]; exit; }

fake=$tmp/checkout
mkdir -p "$fake/tests/sub" "$fake/scripts"
cat >"$fake/tests/sub/helper_mod.py" <<'PY'
X = 1
PY
cat >"$fake/tests/sub/a_test.py" <<'PY'
import json
import xml.dom.minidom
from helper_mod import X
from email.mime import text as mime_text
try:
    import optional_fancy_module
except ImportError:
    optional_fancy_module = None
import subprocess
subprocess.run(["socat", "-V"])
wrapper = ["prlimit", f"--fsize={1024}", "--"]
words = ["watch", "status"]
preload = "/usr/lib/x86_64-linux-gnu/libc.so.6"
PY
cat >"$fake/tests/b_test.sh" <<'SH'
#!/bin/bash
# mbpoll is only named in this comment
local_fn() { echo hi; }
local_fn
VAR=1 timeout 5 sed -n 1p /dev/null | grep -q x && echo "cat is a word in a string"
x=$(tr a b </dev/null)
/usr/bin/python3 - <<'PYEOF'
import tarfile
PYEOF
python3 -c 'import wave'
SH
out=$($py "$root/scripts/package_check/requirements.py" --root "$fake" --scope test)
rc=$?
expect "requirements.py exits 0" test $rc -eq 0
has() { grep -qP "^$1\t$2\t" <<<"$out"; }
expect "dotted import" has python 'import xml\.dom\.minidom'
expect "from-import with its names" has python 'from email\.mime import text'
expect "heredoc to python3" has python 'import tarfile'
expect "python3 -c" has python 'import wave'
expect "subprocess list's program" has program socat
expect "program after VAR= and timeout N" has program sed
expect "program after a pipe" has program grep
expect "program inside \$( )" has program tr
expect "prefix command itself" has program timeout
expect_not() { ! "$@"; }
expect "command list built before it is run" has program prlimit
expect "a list of words is no command" expect_not has program watch
expect "absolute path of a Debian file" has path /usr/lib/x86_64-linux-gnu/libc.so.6
expect "own module left out" expect_not has python 'from helper_mod import X'
expect "ImportError-guarded import left out" expect_not has python 'import optional_fancy_module'
expect "shell function left out" expect_not grep -q local_fn <<<"$out"
expect "builtin echo left out" expect_not has program echo
expect "word in a comment left out" expect_not has program mbpoll
expect "word in a string left out" expect_not has program cat

# A snippet with shell expansions is no Python until the shell has run: left
# out. A .py file that does not parse is an error, named.
echo 'python3 -c "import $module_from_shell"' >"$fake/tests/c_test.sh"
$py "$root/scripts/package_check/requirements.py" --root "$fake" --scope test >/dev/null
expect "unparsable embedded snippet left out" test $? -eq 0
echo 'import (' >"$fake/tests/broken.py"
err=$($py "$root/scripts/package_check/requirements.py" --root "$fake" --scope test 2>&1 >/dev/null)
expect "unparsable .py file: exit 1" test $? -eq 1
expect "unparsable .py file named" grep -q "tests/broken.py:1" <<<"$err"
rm "$fake/tests/broken.py"

reqs=$tmp/reqs.tsv
printf 'python\timport json\ta.py:1\npython\tfrom no_such_module_mwd.sub import thing\ta.py:2\nprogram\tsed\tb.sh:1\nprogram\tno-such-program-mwd\tb.sh:2\npath\t/usr/bin/python3\tc:1\npath\t/no/such/path-mwd\tc:2\n' >"$reqs"
# A module whose own import fails on a missing dependency (pymodbus without
# serial_asyncio was that case): the miss names the dependency.
mkdir -p "$tmp/pylib/brokenpkg_mwd"
echo 'import missing_dependency_mwd' >"$tmp/pylib/brokenpkg_mwd/__init__.py"
printf 'python\timport brokenpkg_mwd\td.py:1\n' >>"$reqs"
misses=$(PYTHONPATH=$tmp/pylib $py "$root/scripts/package_check/probe_tree.py" "$reqs")
rc=$?
expect "probe exits 1 on misses" test $rc -eq 1
expect "missing module named" grep -q "no_such_module_mwd" <<<"$misses"
expect "missing dependency named" grep -q "\[module missing_dependency_mwd\]" <<<"$misses"
expect "missing program named" grep -qP "^program\tno-such-program-mwd\tb.sh:2\t" <<<"$misses"
expect "missing path named" grep -q "/no/such/path-mwd" <<<"$misses"
expect "present ones not reported" expect_not grep -qP "\t(import json|sed|/usr/bin/python3)\t" <<<"$misses"
expect "exactly four misses" test "$(wc -l <<<"$misses")" -eq 4
printf 'python\timport json\ta.py:1\n' >"$reqs"
$py "$root/scripts/package_check/probe_tree.py" "$reqs" >/dev/null
expect "probe exits 0 when nothing is missing" test $? -eq 0

real=$($py "$root/scripts/package_check/requirements.py")
expect "this checkout: pymodbus.client" grep -qP "^python\tfrom pymodbus\.client import" <<<"$real"
for prog in socat mbpoll candump cansend linux.uml; do
  expect "this checkout: program $prog" grep -qP "^program\t$prog\t" <<<"$real"
done
expect "this checkout: /usr/bin/python3 (CMake)" grep -qP "^path\t/usr/bin/python3\t" <<<"$real"
finish
