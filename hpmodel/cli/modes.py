"""Modal analysis of the two-axle vehicles: ``hpmodel modes``."""

from __future__ import annotations

import argparse

from hpmodel import configs, modes, vehicle
from hpmodel.cli.options import CIRCUIT_HELP, UsageError, chosen_assumptions, chosen_vehicle, parameters, uses
from hpmodel.cli.output import save_figure

__all__ = ["add_parsers", "cmd_modes", "OUTPUTS", "USES"]

#: which options each mode uses (:class:`hpmodel.cli.options.Uses`)
USES = {
    "modes": {
        "--vehicle": uses("--circuit", why="--compare compares the full vehicles"),
        "--plot": uses("--compare", why="the figure is the comparison's bar chart"),
        **{
            o: uses("--circuit", why="--compare compares the modal stiffness at rest")
            for o in ("--lateral", "--longitudinal")
        },
    }
}
#: the outputs and their formats
OUTPUTS = {"modes": {"--plot": (".png", ".svg", ".pdf")}}


def cmd_modes(args: argparse.Namespace) -> object:
    """``hpmodel modes``: the modal stiffness, natural modes and equivalent damping of one four-wheel circuit
    (``--circuit``), or the modal stiffness of every four-wheel preset side by side (``--compare``)."""
    if bool(args.circuit) == bool(args.compare):
        raise UsageError("give --circuit NAME|FILE (one circuit) or --compare (every four-wheel preset)")
    p = parameters(args)
    if args.compare:
        rows = modes.compare(params=p, velocity=args.velocity)
        if args.plot:
            save_figure(args, modes.figure(rows))
        if args.json:
            return {"velocity_amplitude_m_per_s": args.velocity, "patterns": modes.PATTERNS, "rows": rows}
        return rows
    config = configs.get(args.circuit)
    system = vehicle.VehicleSystem(
        config, p, assumptions=chosen_assumptions(args), vehicle=chosen_vehicle(args, config)
    )
    rows = modes.table(system, args.velocity, args.lateral, args.longitudinal)
    if args.json:
        stiffness = modes.modal_stiffness(system)
        return {
            "circuit": config.name,
            "vehicle": system.vehicle,
            "velocity_amplitude_m_per_s": args.velocity,
            "patterns": modes.PATTERNS,
            "units": modes.UNITS,
            "coupling": {"modes": list(modes.MODES), "matrix": stiffness.coupling.tolist()},
            "rows": rows,
            "about": {"lateral_m_per_s2": args.lateral, "longitudinal_m_per_s2": args.longitudinal},
            "natural_modes": modes.natural_modes(system, args.lateral, args.longitudinal),
        }
    return rows


def add_parsers(sub: argparse._SubParsersAction, parents: dict) -> None:
    """The ``modes`` command."""
    m = sub.add_parser(
        "modes",
        parents=[parents["common"], parents["assumptions"], parents["vehicle"]],
        help="modal stiffness of bounce, pitch, roll and warp, natural modes and modal damping (two axles)",
    )
    m.add_argument("--circuit", "--config", metavar="NAME|FILE", help="a four-wheel circuit: " + CIRCUIT_HELP)
    m.add_argument("--compare", action="store_true", help="every four-wheel preset side by side")
    m.add_argument(
        "--velocity",
        type=float,
        default=modes.VELOCITY_AMPLITUDE,
        metavar="M_PER_S",
        help=f"strut velocity amplitude of the equivalent damping [m/s] (default {modes.VELOCITY_AMPLITUDE:g})",
    )
    for option, what in (("--lateral", "lateral"), ("--longitudinal", "longitudinal (braking negative)")):
        m.add_argument(
            option,
            type=float,
            default=0.0,
            metavar="M_PER_S2",
            help=f"the natural modes about the static state under a steady {what} acceleration [m/s^2] (default 0: "
            "at rest)",
        )
    m.add_argument("--plot", help="with --compare: the bar chart of the modal stiffnesses (.png, .svg or .pdf)")
    m.set_defaults(run=cmd_modes)
