"""ISO 8608 roads and ISO 2631-1 weightings: ``hpmodel road``, ``hpmodel weighting``."""

from __future__ import annotations

import argparse

from hpmodel import damping, excitation, files, metrics
from hpmodel.cli.options import NO_PARAMETERS, PLOT_FORMATS, TABLE_FORMATS, parameters
from hpmodel.cli.output import plot, save_table, warn

__all__ = ["add_parsers", "cmd_road", "cmd_weighting", "OUTPUTS", "USES"]

#: which options each command of this group and its modes use (:class:`hpmodel.cli.options.Uses`)
USES = {
    "weighting": NO_PARAMETERS,
}

#: the outputs of this group's commands and the formats they may take
OUTPUTS = {"road": {"--out": TABLE_FORMATS, "--plot": PLOT_FORMATS}}


def cmd_road(args: argparse.Namespace) -> object:
    """``hpmodel road``: two ISO 8608 tracks at a speed, as the CSV ``--excitation csv:FILE`` reads, and
    the realised PSD and coherence of the same road against the class (flagged where it is too short)."""
    track = 2 * parameters(args).vehicle.tyre_half_track
    road = excitation.random_road(args.road_class, args.speed, args.duration, args.seed, track)
    x, left, right = excitation.road_profile(
        args.road_class, excitation.road_length(args.speed, args.duration), args.seed, track
    )
    check = {
        "speed_m_per_s": args.speed,
        "duration_s": args.duration,
        "seed": args.seed,
        "track_m": track,
        "samples": len(road.time),
        **excitation.road_check(args.road_class, x, left, right, track),
    }
    warn("road", check)
    if args.out:
        save_table(
            args, args.out, lambda: files.write_table(args.out, {"t": road.time, "x_ol": road.x_ol, "x_or": road.x_or})
        )
        check["out"] = args.out
    if args.plot:
        plot(
            args,
            road.label,
            road.time,
            {"road profile [m]": {"left track": road.x_ol, "right track": road.x_or}},
            "time [s]",
        )
    if args.json:
        return check
    rows = [
        {
            "track": k,
            "g_d_n0_m3": v["g_d_n0_m3"],
            "class_g_d_n0_m3": check["g_d_n0_class_m3"],
            "waviness": v["waviness"],
            "class_waviness": 2.0,
        }
        for k, v in check["tracks"].items()
    ]
    return rows + [
        {
            "track": f"coherence at {c['n_cycles_per_m']} cycles/m",
            "g_d_n0_m3": c["realised"],
            "class_g_d_n0_m3": c["model"],
            "waviness": "",
            "class_waviness": "",
        }
        for c in check["coherence"]
    ]


def cmd_weighting(args: argparse.Namespace) -> object:
    """``hpmodel weighting``: the gain of an ISO 2631-1 weighting at the given frequencies."""
    f = damping.parse_velocities(args.frequencies, "frequencies")
    return [
        {"weighting": args.weighting, "frequency_hz": float(fi), "gain": float(g)}
        for fi, g in zip(f, metrics.gain(args.weighting, f))
    ]


def add_parsers(sub: argparse._SubParsersAction, parents: dict) -> None:
    """The sub-commands of this group (their parents: ``common``, ``valve``, ``assumptions``)."""
    rd = sub.add_parser("road", parents=[parents["common"]], help="two ISO 8608 random road tracks as a CSV excitation")
    rd.add_argument(
        "--class",
        dest="road_class",
        required=True,
        choices=tuple(excitation.ROAD_CLASSES),
        help="ISO 8608 road class (A smoothest ... H)",
    )
    rd.add_argument("--speed", type=float, default=25.0, help="vehicle speed [m/s]")
    rd.add_argument("--duration", type=float, default=60.0, help="driven time [s]")
    rd.add_argument("--seed", type=int, default=1, help="seed of the random phases (same seed, same road)")
    rd.add_argument(
        "--out",
        help="write t, x_ol, x_or to this table (.csv, read by simulate --excitation csv:FILE; .json or .parquet)",
    )
    rd.add_argument("--plot", help="write a plot of both tracks (.png, .svg or .pdf)")
    rd.set_defaults(run=cmd_road)

    w = sub.add_parser("weighting", parents=[parents["common"]], help="gain of an ISO 2631-1 frequency weighting")
    w.add_argument("weighting", choices=tuple(metrics.WEIGHTINGS), help="Wk vertical, Wd horizontal, We rotational")
    w.add_argument(
        "--frequencies", default="0.5,1,2,4,8,16,31.5,63", metavar="F1,F2,...|START:STOP:N", help="frequencies [Hz]"
    )
    w.set_defaults(run=cmd_weighting)
