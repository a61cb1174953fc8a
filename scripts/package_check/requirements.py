#!/usr/bin/python3
"""What the project's scripts need from the system: Python imports and programs.

Reads the project's own files (never runs them) and prints one requirement a
line, for check_package_list.sh to look for in a tree that has only the Debian
packages of scripts/debian-packages.txt:

    python import pymodbus.client            <- tests/drivers/modbus/x.py:12
    python from pymodbus.client import ModbusSerialClient   <- ...
    program socat                            <- tests/daemon/plc/plc_rtu_test.py:40
    path /usr/bin/python3                    <- tests/daemon/plc/CMakeLists.txt:19

Python: every import statement of every .py file (and of python3 heredocs and
`python3 -c` strings in shell scripts), dotted and `from` forms alike, except
the project's own modules and imports guarded by `except ImportError`.

Programs: the command words of the shell scripts (and of the command lists
that Python passes to subprocess, and of CMake's add_test COMMANDs). A word
counts as a program when this machine resolves it, on the system PATH, to a
file that a Debian package other than the project's own installed: that
filters out shell functions, variables and words of prose. So a program the
machine does not have is not named here; a test that runs one fails on the
machine itself, which says so plainly.

Scopes: `test` (tests/, bench/, scripts/test and what it sources, CMake files)
and `demo` (scripts/demo, what it sources and the scripts it runs).
"""
from __future__ import annotations

import argparse
import ast
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SYSTEM_PATH = ["/usr/local/sbin", "/usr/local/bin", "/usr/sbin", "/usr/bin", "/sbin", "/bin"]
OWN_PACKAGES = {"mwdd"}

SCOPES = {
    "test": ["tests", "bench", "scripts/test", "scripts/lib.sh", "scripts/package_check",
             "CMakeLists.txt", "cmake", "core/CMakeLists.txt", "daemon", "drivers", "tools",
             "geo", "survey_log", ".ci"],
    "demo": ["scripts/demo", "scripts/lib.sh", "scripts/paper_side_by_side.py", "scripts/package_check"],
}
SKIP_DIRS = {"build", "__pycache__", ".git", "node_modules"}

SHELL_KEYWORDS = {
    "if", "then", "else", "elif", "fi", "for", "while", "until", "do", "done", "case", "esac",
    "in", "function", "select", "time", "!", "{", "}", "[[", "]]", "coproc",
}
SHELL_BUILTINS = {
    ".", ":", "[", "alias", "bg", "bind", "break", "builtin", "caller", "cd", "command", "compgen",
    "complete", "continue", "declare", "dirs", "disown", "echo", "enable", "eval", "exec", "exit",
    "export", "false", "fc", "fg", "getopts", "hash", "help", "history", "jobs", "kill", "let",
    "local", "logout", "mapfile", "popd", "printf", "pushd", "pwd", "read", "readarray",
    "readonly", "return", "set", "shift", "shopt", "source", "suspend", "test", "times", "trap",
    "true", "type", "typeset", "ulimit", "umask", "unalias", "unset", "wait",
}
# Words after which the next word is again a command (prefix commands). The
# value is how many option-less arguments they take before the command.
PREFIX_COMMANDS = {"exec": 0, "command": 0, "nohup": 0, "sudo": 0, "setsid": 0, "env": 0,
                   "timeout": 1, "nice": 0, "stdbuf": 0, "xargs": 0, "chroot": 1, "time": 0,
                   "unshare": 0, "ionice": 0, "taskset": 1, "prlimit": 0, "faketime": 1,
                   "ip": 0, "script": 0}
SEPARATORS = {";", "|", "||", "&&", "&", "(", ")", ";;", "|&", "`", "$(", "{", "}", "!"}


class Requirements:
    def __init__(self) -> None:
        self.items: dict[tuple[str, str], str] = {}

    def add(self, kind: str, what: str, where: str) -> None:
        self.items.setdefault((kind, what), where)


def rel(path: Path) -> str:
    return str(path.relative_to(ROOT))


def project_files(scope: str) -> list[Path]:
    files: list[Path] = []
    for entry in SCOPES[scope]:
        p = ROOT / entry
        if p.is_file():
            files.append(p)
        elif p.is_dir():
            for dirpath, dirnames, filenames in os.walk(p):
                dirnames[:] = [d for d in dirnames if d not in SKIP_DIRS]
                files.extend(Path(dirpath) / f for f in filenames)
    return sorted(set(files))


def local_python_modules() -> set[str]:
    """Top-level names that are the project's own Python modules or packages."""
    names: set[str] = set()
    for dirpath, dirnames, filenames in os.walk(ROOT):
        dirnames[:] = [d for d in dirnames if d not in SKIP_DIRS]
        for f in filenames:
            if f.endswith(".py"):
                names.add(f[:-3])
        if "__init__.py" in filenames:
            names.add(Path(dirpath).name)
    return names


def file_kind(path: Path) -> str:
    if path.suffix == ".py":
        return "python"
    if path.suffix == ".sh" or path.name in {"test", "demo", "run"}:
        return "shell"
    if path.name == "CMakeLists.txt" or path.suffix == ".cmake":
        return "cmake"
    if path.suffix == "" and path.is_file():
        try:
            first = path.open("rb").readline()
        except OSError:
            return ""
        if first.startswith(b"#!"):
            if b"python" in first:
                return "python"
            if b"sh" in first:
                return "shell"
    return ""


# ---- Python ---------------------------------------------------------------

def guarded_by_import_error(node: ast.AST, parents: dict[ast.AST, ast.AST]) -> bool:
    """True when the import sits in a try whose handlers catch ImportError."""
    child, p = node, parents.get(node)
    while p is not None:
        if isinstance(p, ast.Try) and child in p.body:
            for h in p.handlers:
                names = []
                if h.type is None:
                    names = ["*"]
                elif isinstance(h.type, ast.Tuple):
                    names = [getattr(e, "id", "") for e in h.type.elts]
                else:
                    names = [getattr(h.type, "id", "")]
                if {"ImportError", "ModuleNotFoundError", "*"} & set(names):
                    return True
        child, p = p, parents.get(p)
    return False


def scan_python_source(source: str, where: str, req: Requirements, local: set[str],
                       embedded: bool = False) -> None:
    """embedded: a snippet inside a shell script, which may hold shell expansions
    that make it no Python until the shell has run; one that does not parse is
    left out (a .py file that does not parse is an error)."""
    try:
        tree = ast.parse(source)
    except SyntaxError as e:
        if not embedded:
            req.add("error", f"cannot parse Python: {e.msg}", f"{where}:{e.lineno}")
        return
    parents = {c: p for p in ast.walk(tree) for c in ast.iter_child_nodes(p)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            if guarded_by_import_error(node, parents):
                continue
            for a in node.names:
                if a.name.split(".")[0] not in local:
                    req.add("python", f"import {a.name}", f"{where}:{node.lineno}")
        elif isinstance(node, ast.ImportFrom):
            if node.level or not node.module or guarded_by_import_error(node, parents):
                continue
            if node.module.split(".")[0] in local or node.module == "__future__":
                continue
            names = ", ".join(a.name for a in node.names if a.name != "*")
            stmt = f"from {node.module} import {names}" if names else f"import {node.module}"
            req.add("python", stmt, f"{where}:{node.lineno}")
        elif isinstance(node, ast.Call):
            scan_python_call(node, where, req)
        elif isinstance(node, (ast.List, ast.Tuple)) and len(node.elts) >= 2:
            # A command line built before it is run: ["prlimit", "--fsize=1", "--"] + cmd.
            # Only lists that look like one: the second word is an option.
            first, second = node.elts[0], node.elts[1]
            if isinstance(second, ast.JoinedStr) and second.values:
                second = second.values[0]
            option_next = (isinstance(second, ast.Constant) and isinstance(second.value, str)
                           and second.value.startswith("-"))
            if isinstance(first, ast.Constant) and isinstance(first.value, str) and option_next:
                add_program_word(first.value, f"{where}:{node.lineno}", req)
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            # An absolute path to a file that a Debian package installs (a
            # library to preload, a helper): it must be in the tree too.
            if re.match(r"^/(usr|lib|bin|sbin|etc)/[\w.+/-]+$", node.value):
                add_program_word(node.value, f"{where}:{node.lineno}", req)


def scan_python_call(node: ast.Call, where: str, req: Requirements) -> None:
    """subprocess.run(["prog", ...]), Popen(...), shutil.which("prog")."""
    func = node.func
    name = func.attr if isinstance(func, ast.Attribute) else getattr(func, "id", "")
    if not node.args:
        return
    arg = node.args[0]
    if name in {"run", "Popen", "call", "check_call", "check_output"}:
        if isinstance(arg, (ast.List, ast.Tuple)) and arg.elts:
            first = arg.elts[0]
            if isinstance(first, ast.Constant) and isinstance(first.value, str):
                add_program_word(first.value, f"{where}:{node.lineno}", req)
        elif isinstance(arg, ast.Constant) and isinstance(arg.value, str):
            scan_shell_text(arg.value, f"{where}:{node.lineno}", req, set())
    elif name == "which" and isinstance(arg, ast.Constant) and isinstance(arg.value, str):
        add_program_word(arg.value, f"{where}:{node.lineno}", req)


# ---- Shell ------------------------------------------------------------------

def shell_functions(text: str) -> set[str]:
    names = set(re.findall(r"^\s*(?:function\s+)?([A-Za-z_][\w-]*)\s*\(\)", text, re.M))
    names |= set(re.findall(r"^\s*function\s+([A-Za-z_][\w-]*)", text, re.M))
    return names


def shell_lines(text: str):
    """Logical lines with their numbers, comments dropped, continuations joined."""
    buf, start = "", 0
    for no, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if not buf:
            start = no
        if stripped.startswith("#"):
            continue
        if line.rstrip().endswith("\\"):
            buf += line.rstrip()[:-1] + " "
            continue
        yield start, buf + line
        buf = ""
    if buf:
        yield start, buf


def tokens(line: str) -> list[str]:
    lex = shlex.shlex(line, posix=True, punctuation_chars=";&|()")
    lex.whitespace_split = True
    lex.commenters = "#"
    out = []
    try:
        for t in lex:
            out.append(t)
    except ValueError:  # an unbalanced quote on a joined line: take what was read
        pass
    return out


HEREDOC = re.compile(r"<<-?\s*(['\"]?)([A-Za-z_]\w*)\1")


def split_heredocs(text: str):
    """The shell text without heredoc bodies, and the bodies with their opening lines."""
    outer, bodies = [], []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        outer.append(line)
        m = HEREDOC.search(line) if not line.lstrip().startswith("#") else None
        i += 1
        if not m:
            continue
        start, body = i, []
        while i < len(lines) and lines[i].strip() != m.group(2):
            body.append(lines[i])
            outer.append("")
            i += 1
        outer.append("")  # the terminator line
        i += 1
        bodies.append((line, start, "\n".join(body)))
    return "\n".join(outer), bodies


def scan_shell_text(text: str, where: str, req: Requirements, functions: set[str],
                    base_line: int = 0) -> None:
    functions = functions | shell_functions(text)
    text, bodies = split_heredocs(text)
    for opener, start, body in bodies:
        if re.search(r"\bpython3?\b", opener):
            scan_python_source(body, where, req, LOCAL_MODULES, embedded=True)
        elif re.search(r"\b(cat|tee)\b", opener):  # a script written out (a guest's init, ...)
            scan_shell_text(body, where, req, functions, base_line + start)
    for m in re.finditer(r"python3?\s+-c\s+(['\"])(.*?)\1", text, re.S):
        scan_python_source(m.group(2), where, req, LOCAL_MODULES, embedded=True)
    for no, line in shell_lines(text):
        line = re.sub(r"\$?\(\(.*?\)\)", " ", line)  # arithmetic
        line = line.replace("$(", " ( ")
        toks = tokens(line)
        at_command, pending_args = True, 0
        for t in toks:
            if t in SEPARATORS or t in {"then", "do", "else", "elif", "if", "while", "until", "!"}:
                at_command, pending_args = True, 0
                continue
            if not at_command:
                continue
            if re.match(r"^[A-Za-z_]\w*(\[.*\])?\+?=", t):  # VAR=value before a command
                continue
            if pending_args:
                if not t.startswith("-"):
                    pending_args -= 1
                continue
            if t.startswith("-"):  # options of a prefix command
                continue
            word = t
            if word in PREFIX_COMMANDS:
                add_program_word(word, f"{where}:{base_line + no}", req)
                pending_args = PREFIX_COMMANDS[word]
                if word == "ip":  # `ip netns exec NS cmd`: the rest is not a command here
                    at_command = False
                continue
            at_command = False
            if word in functions or word in SHELL_BUILTINS or word in SHELL_KEYWORDS:
                continue
            add_program_word(word, f"{where}:{base_line + no}", req)


# ---- CMake ----------------------------------------------------------------

def scan_cmake(text: str, where: str, req: Requirements) -> None:
    for m in re.finditer(r"add_test\s*\(\s*NAME\s+\S+\s+COMMAND\s+(\S+)", text):
        add_program_word(m.group(1), f"{where}:{text.count(chr(10), 0, m.start()) + 1}", req)
    for m in re.finditer(r"(/usr/s?bin/[\w+-]+(?:\.[\w+-]+)*)", text):
        req.add("path", m.group(1), f"{where}:{text.count(chr(10), 0, m.start()) + 1}")


# ---- Programs ---------------------------------------------------------------

_owners: dict[str, str] = {}


def debian_owner(path: str) -> str | None:
    """The Debian package that installed path (either side of the /usr merge), or None."""
    if not _owners:
        info = Path("/var/lib/dpkg/info")
        for lst in info.glob("*.list"):
            pkg = lst.stem.split(":")[0]
            for line in lst.read_text(errors="replace").splitlines():
                _owners.setdefault(line, pkg)
    candidates = [path, os.path.realpath(path)]
    for c in list(candidates):
        for a, b in (("/usr/bin/", "/bin/"), ("/usr/sbin/", "/sbin/"), ("/usr/lib/", "/lib/"),
                     ("/bin/", "/usr/bin/"), ("/sbin/", "/usr/sbin/"), ("/lib/", "/usr/lib/")):
            if c.startswith(a):
                candidates.append(b + c[len(a):])
    for c in candidates:
        if c in _owners:
            return _owners[c]
    return None


def add_program_word(word: str, where: str, req: Requirements) -> None:
    if not word or "$" in word or "=" in word or "`" in word or "*" in word:
        return
    if word.startswith("/"):
        owner = debian_owner(word)
        if owner and owner not in OWN_PACKAGES:
            req.add("path", word, where)
        return
    if "/" in word or not re.match(r"^[\w.+-]+$", word):
        return
    for d in SYSTEM_PATH:
        candidate = os.path.join(d, word)
        if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            owner = debian_owner(candidate)
            if owner and owner not in OWN_PACKAGES:
                req.add("program", word, where)
            return


# ---- Main -------------------------------------------------------------------

LOCAL_MODULES: set[str] = set()


def collect(scope: str) -> Requirements:
    req = Requirements()
    for path in project_files(scope):
        kind = file_kind(path)
        if not kind:
            continue
        try:
            text = path.read_text(errors="replace")
        except OSError as e:
            req.add("error", f"cannot read: {e.strerror}", rel(path))
            continue
        if kind == "python":
            scan_python_source(text, rel(path), req, LOCAL_MODULES)
        elif kind == "shell":
            scan_shell_text(text, rel(path), req, set())
        elif kind == "cmake":
            scan_cmake(text, rel(path), req)
    return req


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scope", choices=sorted(SCOPES), action="append",
                    help="what to scan (default: all scopes)")
    ap.add_argument("--root", type=Path, help="the checkout to scan (default: this one)")
    args = ap.parse_args()
    global ROOT
    if args.root:
        ROOT = args.root.resolve()
    LOCAL_MODULES.update(local_python_modules())
    merged: dict[tuple[str, str], str] = {}
    for scope in args.scope or sorted(SCOPES):
        for key, where in collect(scope).items.items():
            merged.setdefault(key, where)
    errors = [(what, where) for (kind, what), where in merged.items() if kind == "error"]
    for what, where in errors:
        print(f"requirements.py: {where}: {what}", file=sys.stderr)
    if errors:
        return 1
    for (kind, what), where in sorted(merged.items()):
        print(f"{kind}\t{what}\t{where}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
