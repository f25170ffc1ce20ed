"""The vehicle for other tools: ``hpmodel export`` (FMU, C)."""

from __future__ import annotations

import argparse

from hpmodel import configs, export, vehicle
from hpmodel.cli.options import CIRCUIT_HELP, Failed, chosen_assumptions, chosen_valve, parameters
from hpmodel.model import MODELS

__all__ = ["add_parsers", "cmd_export"]


def cmd_export(args: argparse.Namespace) -> object:
    """``hpmodel export``: the vehicle system as an FMU or C sources (:mod:`hpmodel.export`), with what it holds."""
    system = vehicle.VehicleSystem(
        configs.get(args.config),
        parameters(args),
        args.model,
        chosen_valve(args),
        chosen_assumptions(args),
        compressible=args.compressible,
    )
    try:
        result = export.export(system, args.out, args.format)
    except export.CompileError as err:
        row = {"format": args.format, "out": args.out, "success": False, "message": str(err)}
        raise Failed(row if args.json else [row], str(err)) from None
    if args.json:
        return result
    rows = [
        {"kind": kind, "name": r["name"], "unit": r["unit"] or "-", "start": r.get("start", "")}
        for kind in ("inputs", "states", "outputs", "parameters")
        for r in result[kind]
    ]
    rows += [
        {"kind": "not exported", "name": name, "unit": "", "start": why} for name, why in result["not_exported"].items()
    ]
    return rows + [{"kind": "written", "name": ", ".join(result["files"]), "unit": "", "start": ""}]


def add_parsers(sub: argparse._SubParsersAction, parents: dict) -> None:
    """The sub-commands of this group (their parents: ``common``, ``valve``, ``assumptions``)."""
    ex = sub.add_parser(
        "export",
        parents=[parents["common"], parents["valve"], parents["assumptions"]],
        help="the vehicle as an FMI 3.0 Model Exchange FMU or as C sources, for other tools",
    )
    ex.add_argument("--config", "--circuit", required=True, metavar="NAME|FILE", help=CIRCUIT_HELP)
    ex.add_argument("--model", choices=MODELS, default="derived")
    ex.add_argument(
        "--compressible",
        action="store_true",
        help="chamber pressures and floating pistons as states (derived model; the damping valve explicit)",
    )
    ex.add_argument(
        "--format",
        choices=tuple(export.FORMATS),
        default="fmu",
        help="fmu: compiled for this platform (needs a C compiler); c: rhs, Jacobian and outputs as C",
    )
    ex.add_argument(
        "--out",
        required=True,
        metavar="NAME.fmu|NAME.c",
        help="the file to write (with --format c its header NAME.h beside it)",
    )
    ex.set_defaults(run=cmd_export)
