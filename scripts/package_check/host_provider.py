"""Which Debian package provides a missing requirement on this machine, if any.

    host_provider.py KIND WHAT DETAIL

Prints the package name (for the message of check_package_list.sh), or
nothing when this machine does not have it from a Debian package either.
"""
import importlib.util
import os
import re
import shutil
import sys

from requirements import debian_owner  # dpkg's file lists, both sides of the /usr merge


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
    pkg = (debian_owner(path) or "") if path else ""
    if pkg:
        print(f"Debian package {pkg}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
