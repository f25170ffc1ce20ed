"""``python -m derive [--check] [--out DIR]``: regenerate ``generated/`` and ``docs/errata.md``.

``--check`` regenerates into a temporary folder and exits 1, naming the stale
files, if anything differs from what is committed. Generation runs with
``PYTHONHASHSEED=0`` so that regenerating gives identical bytes.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m derive", description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if generated files are stale")
    parser.add_argument("--out", type=Path, help="write below this folder instead of the repository")
    args = parser.parse_args(argv)
    if os.environ.get("PYTHONHASHSEED") != "0":
        env = dict(os.environ, PYTHONHASHSEED="0")
        os.execvpe(sys.executable, [sys.executable, "-m", "derive", *(argv or sys.argv[1:])], env)
    from derive import generate
    from derive.emit import ROOT

    if not args.check:
        for path in generate.write(args.out or ROOT):
            print(f"wrote {path}")
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        written = generate.write(Path(tmp))
        stale = [p.relative_to(tmp) for p in written
                 if not (ROOT / p.relative_to(tmp)).exists()
                 or (ROOT / p.relative_to(tmp)).read_bytes() != p.read_bytes()]
    if stale:
        print("stale generated files (run `python -m derive`):", *stale, sep="\n  ", file=sys.stderr)
        return 1
    print("generated files are current")
    return 0


if __name__ == "__main__":
    sys.exit(main())
