"""The thesis' own commands: ``hpmodel identify``, ``errata``, ``regenerate``, ``reproduce``."""

from __future__ import annotations

import argparse
import dataclasses
import os
import subprocess
import sys
from pathlib import Path

from hpmodel import fitting, vehicle
from hpmodel.cli.options import NO_PARAMETERS, Failed, UsageError, Uses, parameters, uses
from hpmodel.cli.output import table
from hpmodel.thesis import errata, identification
from hpmodel.thesis import reproduce as rp

__all__ = ["add_parsers", "checkout", "cmd_errata", "cmd_identify", "cmd_regenerate", "cmd_reproduce", "USES"]

#: which options each command of this group and its modes use (:class:`hpmodel.cli.options.Uses`)
USES = {
    "identify": {
        "--scheduler": uses("--table=3.6", why="tables 3.5 and 4 are one optimisation each"),
        **{o: uses("--table=4") for o in ("--estimate", "--roll-axis", "--time-domain")},
    },
    "errata": NO_PARAMETERS,
    "regenerate": NO_PARAMETERS,
    "reproduce": {
        "--full": Uses(
            (("!--only",), ("--only=design|ride",)),
            "--full adds the design section's fronts and the ride section's spectral check",
        )
    },
}


def cmd_identify(args: argparse.Namespace) -> object:
    """``hpmodel identify``: the values the thesis leaves unstated, fitted to its tables: the pipe length to
    Table 3.5, the interconnection valves to Table 3.6, chapter 4's readings with ``--table 4``."""
    if args.table == "4":
        return _identify_chapter4(args)
    if args.table == "3.6":
        results = identification.identify_interconnection_valves(parameters(args), scheduler=args.scheduler)
        failed = [f"{c}: {r.message}" for c, r in results.items() if not r.success]
        if args.json:
            out = {c: r.as_dict() for c, r in results.items()}
            if failed:
                raise Failed(out, "Ipopt did not solve " + "; ".join(failed))
            return out
        return [
            {
                "config": c["config"],
                "velocity_m_per_s": c["velocity_m_per_s"],
                "thesis": " ".join(f"{t:+.2f}" for t in c["thesis"]),
                "published": " ".join(f"{t:+.3f}" for t in c["published"]),
            }
            for r in results.values()
            for c in r.extra["cells"]
        ] + [
            {
                "config": name,
                "velocity_m_per_s": "",
                "thesis": ", ".join(
                    f"{k} = {x:.4g} +- {r.standard_errors[k] or float('nan'):.2g}" for k, x in r.estimates.items()
                ),
                "published": r.message
                if r.residual_norm is None
                else f"residual norm {r.residual_norm:.3f}, {r.message}",
            }
            for name, r in results.items()
        ]
    result = identification.identify_pipe_length(parameters(args))
    if args.json:
        if not result.success:
            raise Failed(result.as_dict(), f"Ipopt did not solve the identification: {result.message}")
        return result.as_dict()
    return [
        {
            "config": c["config"],
            "diameter_m": c["diameter_m"],
            "velocity_m_per_s": c["velocity_m_per_s"],
            "thesis": " ".join(f"{t:+.2f}" for t in c["thesis"]),
            "published": " ".join(f"{t:+.3f}" for t in c["published"]),
        }
        for c in result.extra["cells"]
    ] + [
        {
            "config": f"L = {result.estimates['pipe.length']:.4f} m +- {result.standard_errors['pipe.length']:.4f}",
            "diameter_m": "",
            "velocity_m_per_s": "",
            "thesis": "",
            "published": result.message,
        }
    ]


def _identify_chapter4(args) -> object:
    """``identify --table 4``: the readings chapter 4 leaves unstated, fitted to its values."""
    names = tuple(n.strip() for n in args.estimate.split(",")) if args.estimate else identification.CHAPTER_4_DEFAULT
    assumptions = dataclasses.replace(vehicle.THESIS, roll_axis=args.roll_axis)
    targets = {k: v[3] for k, v in identification.CHAPTER_4_TIME_DOMAIN.items()} if args.time_domain else None
    try:
        result = identification.identify_chapter4(names, parameters(args), targets, assumptions=assumptions)
    except fitting.FitError as err:
        raise UsageError(str(err)) from None
    out = result.as_dict()
    if args.json:
        if not result.success:
            raise Failed(out, f"Ipopt did not solve the identification: {result.message}")
        return out
    rows = [
        {
            "value": v["value"],
            "thesis": v["target"],
            "before": v["before"],
            "after": v["after"],
            "within_10_percent": "yes" if v["within_after"] else "no",
        }
        for v in result.extra["values"]
    ]
    rows += [
        {
            "value": f"{k} = {x:.4g} {result.extra['units'][k]}",
            "thesis": "",
            "before": f"SE {result.standard_errors[k]:.2g}" if result.standard_errors[k] is not None else "SE -",
            "after": "identified" if result.extra["identified"][k] else "not identified by these values",
            "within_10_percent": result.message,
        }
        for k, x in result.estimates.items()
    ]
    if not result.success:
        raise Failed(rows, f"Ipopt did not solve the identification: {result.message}")
    return rows


def cmd_errata(args: argparse.Namespace) -> object:
    """``hpmodel errata``: the printed equations against the derivation (:mod:`hpmodel.thesis.errata`)."""
    return errata.report() if args.json else errata.rows()


def checkout(start: Path | None = None) -> Path | None:
    """The hpmodel checkout holding ``start`` (default: the working directory) or this package: the
    nearest folder upwards with ``derive/__main__.py`` and ``generated/``; None if there is none."""
    for origin in [start] if start else [Path.cwd(), Path(__file__).resolve().parent]:
        for folder in (origin, *origin.parents):
            if (folder / "derive" / "__main__.py").is_file() and (folder / "generated").is_dir():
                return folder
    return None


def cmd_regenerate(args: argparse.Namespace) -> object:
    """``hpmodel regenerate``: ``python -m derive`` in the checkout (``--check``: fail if ``generated/`` is
    stale), with its output."""
    root = checkout()
    if root is None:
        raise UsageError(
            f"regenerate works in a checkout of hpmodel (a folder with derive/ and generated/); none "
            f"holds {Path.cwd()} or the installed package {Path(__file__).resolve().parent}: run it from "
            "the repository"
        )
    try:
        import sympy  # noqa: F401
    except ImportError:
        raise UsageError("regenerate needs sympy: pip install '.[derive]' (or '.[test]')") from None
    cmd = (
        [sys.executable, "-m", "derive"]
        + (["--check"] if args.check else [])
        + (["--no-cache"] if args.no_cache else [])
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(filter(None, [str(root), os.environ.get("PYTHONPATH")]))}
    done = subprocess.run(cmd, cwd=root, capture_output=True, text=True, env=env)
    result = {
        "command": " ".join(cmd),
        "checkout": str(root),
        "returncode": done.returncode,
        "output": (done.stdout + done.stderr).strip(),
    }
    if done.returncode:
        raise Failed(result, result["output"] or f"{result['command']} failed")
    return result


def cmd_reproduce(args: argparse.Namespace) -> object:
    """``hpmodel reproduce``: every reproduced table and figure written to ``--out``, with a line per section
    (``--verbose``: every value)."""
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {args.out}: is a file; give a folder (it is created if missing)")
    summary = rp.reproduce(out, parameters(args), args.only, args.full)
    if args.json:
        return summary
    counts = summary["section_counts"]  # each section's count and time, what those beyond the thesis found
    sections = [
        {
            "section": n,
            "reproduced": "{reproduced} of {total}".format(**counts[n]) if counts[n]["total"] else "-",
            "time_s": f"{summary['section_seconds'][n]:.1f}",
            **({"beyond the thesis": found} if (found := rp.report.findings(summary, n)) else {}),
        }
        for n in summary["sections"]
    ]
    gaps = summary["gaps"]
    lines = [
        rp.report.headline(summary)
        + (
            f" (published model, each within its tolerance; {gaps} "
            f"{'gap' if gaps == 1 else 'gaps'}: values our models cannot give)"
            if summary["total"]
            else ""
        ),
        "",
        table(sections),
        "",
        f"report: {summary['report']} (beside it report.md, summary.json, a CSV per table and figure"
        + ("" if args.verbose else "; --verbose prints every value here")
        + ")",
    ]
    if args.verbose:
        lines[:0] = [
            table(
                [
                    {k: c[k] for k in ("item", "source", "thesis", "published", "derived", "reproduced")}
                    for group in summary["checks"].values()
                    for c in group
                ]
            ),
            "",
        ]
    return {"output": "\n".join(lines)}


def add_parsers(sub: argparse._SubParsersAction, parents: dict) -> None:
    """The sub-commands of this group (their parents: ``common``, ``valve``, ``assumptions``)."""
    i = sub.add_parser("identify", parents=[parents["common"]], help="identify unstated values from Table 3.5 or 3.6")
    i.add_argument(
        "--table",
        choices=("3.5", "3.6", "4"),
        default="3.5",
        help="3.5: pipe length; 3.6: normally-open valve d and closed velocity; 4: the readings "
        "chapter 4 leaves unstated, from its values (section 4.3's time responses and section "
        "4.5's transmissibility peaks)",
    )
    i.add_argument(
        "--time-domain",
        action="store_true",
        help="with --table 4: fit to section 4.3's time-domain values only (faster)",
    )
    i.add_argument(
        "--estimate",
        help="with --table 4: comma-separated readings from "
        f"{', '.join(identification.CHAPTER_4_READINGS)} (default "
        f"{', '.join(identification.CHAPTER_4_DEFAULT)})",
    )
    i.add_argument("--roll-axis", choices=vehicle.ROLL_AXES, default="cg", help="with --table 4: the roll axis")
    i.add_argument(
        "--scheduler",
        metavar="local[:WORKERS]|ADDRESS",
        help="with --table 3.6: each configuration's fit on a Dask worker (needs hpmodel[dask])",
    )
    i.set_defaults(run=cmd_identify)

    e = sub.add_parser("errata", parents=[parents["common"]], help="printed equations against the derivation")
    e.set_defaults(run=cmd_errata)

    g = sub.add_parser("regenerate", parents=[parents["common"]], help="regenerate generated/ (python -m derive)")
    g.add_argument("--check", action="store_true", help="fail if generated/ is stale")
    g.add_argument(
        "--no-cache", action="store_true", help="recompute every displayed errata difference (ignore derive/shown.json)"
    )
    g.set_defaults(run=cmd_regenerate)

    r = sub.add_parser("reproduce", parents=[parents["common"]], help="every reproduced table and figure")
    r.add_argument("--out", default="reproduction", help="output folder (default: reproduction)")
    r.add_argument(
        "--only",
        choices=rp.SECTIONS,
        help="one section: chapter3 (Tables 3.3-3.6, Figs 3.2-3.15), "
        "chapter4 (Figs 4.3-4.9), transmissibility (Figs 4.10-4.15), limits (quasi-static physical limits), "
        "ride (beyond the thesis: each configuration on an ISO 8608 road and in a sine with dwell, with --full the "
        "spectral answer's check against the time domain), "
        "design (beyond the thesis: the thesis' designs on the ride-roll plane, with --full their fronts)",
    )
    r.add_argument(
        "--full",
        action="store_true",
        help="add the heavier studies: every configuration's ride-roll front (about 6 minutes more) and the spectral "
        "ride answer against the time domain over road classes and speeds (about 15 minutes more)",
    )
    r.set_defaults(run=cmd_reproduce)
