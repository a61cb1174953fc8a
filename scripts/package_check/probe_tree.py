"""Runs inside the clean tree: tries each requirement, prints the misses.

Input: requirements.py's lines (kind, what, where). Output, one miss a line:
kind, what, where, detail (tab-separated). Exit 0 when nothing is missing,
1 when something is.
"""
import os
import shutil
import sys

PATH = "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"


def main() -> int:
    misses = []
    with open(sys.argv[1]) as f:
        rows = [line.rstrip("\n").split("\t") for line in f if line.strip()]
    for kind, what, where in rows:
        if kind == "python":
            try:
                exec(what, {})
            except ImportError as e:  # also ModuleNotFoundError
                missing = getattr(e, "name", None) or ""
                detail = f"{type(e).__name__}: {e}"
                misses.append((kind, what, where, detail + (f" [module {missing}]" if missing else "")))
            except Exception as e:  # an import that fails in another way fails the tests too
                misses.append((kind, what, where, f"{type(e).__name__}: {e}"))
        elif kind == "program":
            if shutil.which(what, path=PATH) is None:
                misses.append((kind, what, where, "not found on PATH"))
        elif kind == "path":
            if not os.path.exists(what):
                misses.append((kind, what, where, "no such file"))
        else:
            misses.append((kind, what, where, "requirements.py reported an error"))
    for m in misses:
        print("\t".join(m))
    return 1 if misses else 0


if __name__ == "__main__":
    sys.exit(main())
