"""The ``hpmodel`` command.

``hpmodel static``      static properties (Table 3.3) or a load range (Table 3.4)
``hpmodel errata``      the printed equations against the derivation
``hpmodel regenerate``  regenerate ``generated/`` (``python -m derive``), or check it
``hpmodel reproduce``   every reproduced thesis table and figure, with a report

Every command takes ``--json``; parameters come from ``--params FILE.toml`` and
``--set group.field=value``.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from hpmodel import configs, errata, params as hp, reproduce as rp, statics, thesis
from hpmodel.model import MODELS


class UsageError(ValueError):
    """Bad command-line input."""


def _parameters(args) -> hp.Parameters:
    p = hp.Parameters.from_toml(args.params) if args.params else hp.Parameters()
    return p.replace(dict(hp.parse_override(s) for s in args.set or []))


def _models(choice: str) -> tuple[str, ...]:
    return MODELS if choice == "both" else (choice,)


def _loads(text: str, nominal: float) -> list[float]:
    """Loads [N] from ``"table"`` (Table 3.4), ``"a,b,c"`` or ``"start:stop:n"`` in kN."""
    if text == "table":
        return [f * nominal for f in thesis.LOAD_FACTORS]
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            if int(count) < 1:
                raise UsageError(f"--load-range {text!r}: N must be at least 1")
            values = np.linspace(float(start), float(stop), int(count))
        else:
            values = [float(v) for v in text.split(",")]
    except ValueError:
        raise UsageError(f"--load-range {text!r}: use kN values a,b,c or START:STOP:N") from None
    if any(v <= 0 for v in values):
        raise UsageError(f"--load-range {text!r}: loads must be positive (kN)")
    return [1e3 * v for v in values]


def _table(rows: list[dict]) -> str:
    if not rows:
        return "(no rows)"
    keys = list(rows[0])
    fmt = lambda v: f"{v:.6g}" if isinstance(v, float) else str(v)  # noqa: E731
    cells = [[fmt(r[k]) for k in keys] for r in rows]
    widths = [max(len(k), *(len(c[i]) for c in cells)) for i, k in enumerate(keys)]
    line = lambda vals: "  ".join(v.rjust(w) for v, w in zip(vals, widths))  # noqa: E731
    return "\n".join([line(keys)] + [line(c) for c in cells])


def cmd_static(args) -> object:
    p = _parameters(args)
    names = args.config or list(configs.PRESETS)
    chosen = [configs.get(n) for n in names]
    if args.load_range is None:
        if args.ride_height_valve:
            raise UsageError("--ride-height-valve goes with --load-range")
        return [statics.static_properties(c, p, m) for m in _models(args.model) for c in chosen]
    loads = _loads(args.load_range, statics.nominal_load(p))
    return [row for m in _models(args.model) for c in chosen
            for row in statics.load_range(c, p, m, loads, args.ride_height_valve)]


def cmd_errata(args) -> object:
    return errata.report() if args.json else errata.rows()


def cmd_regenerate(args) -> object:
    root = Path(__file__).resolve().parent.parent
    if not (root / "derive" / "__main__.py").exists():
        raise UsageError("regenerate needs the repository checkout (derive/) and sympy: pip install '.[derive]'")
    cmd = [sys.executable, "-m", "derive"] + (["--check"] if args.check else [])
    done = subprocess.run(cmd, cwd=root, capture_output=True, text=True)
    result = {"command": " ".join(cmd), "returncode": done.returncode,
              "output": (done.stdout + done.stderr).strip()}
    if done.returncode:
        raise UsageError(result["output"] or f"{result['command']} failed")
    return result


def cmd_reproduce(args) -> object:
    summary = rp.reproduce(Path(args.out), _parameters(args))
    if args.json:
        return summary
    return [{"item": c["item"], "source": c["source"], "thesis": c["thesis"], "published": c["published"],
             "derived": c["derived"], "reproduced": c["reproduced"]}
            for group in summary["checks"].values() for c in group] + [
        {"item": f"{summary['reproduced']} of {summary['total']} values reproduced; report: "
                 f"{Path(args.out) / 'report.md'}", "source": "", "thesis": "", "published": "",
         "derived": "", "reproduced": ""}]


def parser() -> argparse.ArgumentParser:
    top = argparse.ArgumentParser(prog="hpmodel", description=__doc__.splitlines()[0])
    sub = top.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--json", action="store_true", help="print JSON")
    common.add_argument("--params", help="TOML file overriding the thesis parameters")
    common.add_argument("--set", action="append", metavar="GROUP.FIELD=VALUE", help="override one parameter")

    s = sub.add_parser("static", parents=[common], help="static properties (Tables 3.3, 3.4)")
    s.add_argument("--config", action="append", help=f"one of {', '.join(configs.PRESETS)} (repeatable)")
    s.add_argument("--model", choices=(*MODELS, "both"), default="derived")
    s.add_argument("--load-range", nargs="?", const="table", metavar="KN",
                   help="loads in kN (a,b,c or START:STOP:N); alone: the loads of Table 3.4")
    s.add_argument("--ride-height-valve", action="store_true", help="with --load-range: gas volume held")
    s.set_defaults(run=cmd_static)

    e = sub.add_parser("errata", parents=[common], help="printed equations against the derivation")
    e.set_defaults(run=cmd_errata)

    g = sub.add_parser("regenerate", parents=[common], help="regenerate generated/ (python -m derive)")
    g.add_argument("--check", action="store_true", help="fail if generated/ is stale")
    g.set_defaults(run=cmd_regenerate)

    r = sub.add_parser("reproduce", parents=[common], help="every reproduced table and figure")
    r.add_argument("--out", default="reproduction", help="output folder (default: reproduction)")
    r.set_defaults(run=cmd_reproduce)
    return top


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        result = args.run(args)
    except (ValueError, RuntimeError) as err:  # parameter, configuration, input and model errors
        print(f"hpmodel {args.command}: error: {err}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(result, indent=1))
    elif isinstance(result, list):
        print(_table(result))
    else:
        print(result.get("output", result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
