"""Which Debian package provides a missing requirement on this machine, if any.

    host_provider.py KIND WHAT DETAIL

Prints the package name (for the message of check_package_list.sh), or
nothing when this machine does not have it from a Debian package either.
"""
import importlib.util
import os
import re
import shutil
import subprocess
import sys


def owner(path: str) -> str:
    """dpkg's owner of path, trying both sides of the /usr merge."""
    candidates = []
    for p in (path, os.path.realpath(path)):
        candidates.append(p)
        for a, b in (("/usr/bin/", "/bin/"), ("/usr/sbin/", "/sbin/"), ("/usr/lib/", "/lib/")):
            if p.startswith(a):
                candidates.append(b + p[len(a):])
    for p in candidates:
        r = subprocess.run(["dpkg-query", "-S", p], capture_output=True, text=True)
        if r.returncode == 0 and r.stdout and not r.stdout.startswith("diversion"):
            return r.stdout.split(":")[0].split(",")[0].strip()
    return ""


def main() -> int:
    kind, what, detail = sys.argv[1:4]
    path = ""
    if kind == "program":
        path = shutil.which(what, path="/usr/sbin:/usr/bin:/sbin:/bin") or ""
    elif kind == "path":
        path = what if os.path.exists(what) else ""
    elif kind == "python":
        # The module that failed may be a dependency of the one imported.
        m = re.search(r"\[module ([\w.]+)\]", detail)
        name = m.group(1) if m else re.sub(r"^(from|import) ([\w.]+).*$", r"\2", what)
        try:
            spec = importlib.util.find_spec(name)
        except (ImportError, ValueError):
            spec = None
        path = spec.origin if spec and spec.origin and os.path.exists(spec.origin) else ""
    pkg = owner(path) if path else ""
    if pkg:
        print(f"Debian package {pkg}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
