"""The ``hpmodel`` command.

``hpmodel static``      static properties (Table 3.3) or a load range (Table 3.4)
``hpmodel damping``     force-velocity characteristics and roll damping moments
``hpmodel limits``      strut velocities at which each configuration starts to cavitate
``hpmodel fit``         estimate parameters from measured force-velocity data (Ipopt)
``hpmodel identify``    the pipe length the thesis leaves unstated, from Table 3.5
``hpmodel simulate``    time response of the roll-plane vehicle (chapter 4), or of the pitch-plane or full vehicle
``hpmodel modes``       modal stiffness of bounce, pitch, roll and warp, natural modes, modal damping (two axles)
``hpmodel transmissibility``  vertical or roll displacement transmissibility (section 4.5)
``hpmodel ride``        ride metrics of one design on an ISO 8608 road: spectral, or the mean of time-domain runs
``hpmodel export``      the vehicle as an FMI 3.0 Model Exchange FMU or as C sources, for other tools
``hpmodel circuit``     a circuit file: export a preset, check, draw or derive one
``hpmodel errata``      the printed equations against the derivation
``hpmodel regenerate``  regenerate ``generated/`` (``python -m derive``), or check it
``hpmodel reproduce``   every reproduced thesis table and figure, with a report

Every command takes ``--json``; parameters come from ``--params FILE.toml`` and
``--set group.field=value``; ``--verbose`` shows the solvers' own text, ``--quiet`` hides progress.

Exit codes: 0 success; 1 a computation that failed (a fit Ipopt did not solve, a run that stopped or
spent its budget, a sweep or curve with failed designs), after printing the result that says why; 2
bad input (an unknown name, a value out of range, a missing, unwritable or malformed file, an option
the command or its mode does not use, or one that contradicts another (the tables of
:data:`hpmodel.cli.options.USES`), an output whose extension names no format or whose path another
file of the command has), with a one-line message, before any work.

One module per command group (:mod:`~hpmodel.cli.statics`, :mod:`~hpmodel.cli.damping`,
:mod:`~hpmodel.cli.simulate`, :mod:`~hpmodel.cli.modes`, :mod:`~hpmodel.cli.ride`, :mod:`~hpmodel.cli.roads`,
:mod:`~hpmodel.cli.design`, :mod:`~hpmodel.cli.export`, :mod:`~hpmodel.cli.circuit`, :mod:`~hpmodel.cli.thesis`),
each its commands, their parsers and its table of which options each mode uses; the shared parts in
:mod:`~hpmodel.cli.options` and :mod:`~hpmodel.cli.output`.
"""

from __future__ import annotations

import os
import sys

from hpmodel import console
from hpmodel.cli import circuit, damping, design, export, modes, options, ride, roads, simulate, statics, thesis
from hpmodel.cli.options import Failed, Parser, check_options
from hpmodel.cli.output import print_result

__all__ = ["GROUPS", "main", "parser"]

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2
#: the command groups, in the order ``hpmodel --help`` lists them
GROUPS = (statics, damping, simulate, modes, ride, roads, design, export, circuit, thesis)

for _group in GROUPS:
    options.USES.update(getattr(_group, "USES", {}))
    options.OUTPUTS.update(getattr(_group, "OUTPUTS", {}))


def parser() -> Parser:
    """The ``hpmodel`` command's parser: every group's sub-commands."""
    top = Parser(prog="hpmodel", description=__doc__.splitlines()[0])
    sub = top.add_subparsers(dest="command", required=True)
    parents = {
        "common": options.common_parser(),
        "valve": options.valve_parser(),
        "assumptions": options.assumption_parser(),
        "gas": options.gas_parser(),
        "vehicle": options.vehicle_parser(),
    }
    for group in GROUPS:
        group.add_parsers(sub, parents)
    for command in sub.choices.values():  # each command's option strings, for check_options
        command.set_defaults(_options={o: a.dest for a in command._actions for o in a.option_strings})
    return top


def main(argv: list[str] | None = None) -> int:
    """Run one command; return its exit code (module docstring: 0, 1 or 2)."""
    args = parser().parse_args(argv)
    args.file_errors = []
    args._given = getattr(args, "_given", None) or set()
    console.set_verbose(args.verbose)
    console.set_quiet(args.quiet)
    code, failure = EXIT_OK, None
    try:
        check_options(args)
        result = args.run(args)
    except Failed as err:
        result, code, failure = err.result, EXIT_FAILED, str(err)
    except OSError as err:  # a missing or unreadable input file, an unwritable folder
        where = f"{err.filename}: " if err.filename else ""
        print(f"hpmodel {args.command}: error: {where}{err.strerror or err}", file=sys.stderr)
        return EXIT_USAGE
    except ValueError as err:  # parameter, configuration and input errors
        print(f"hpmodel {args.command}: error: {err}", file=sys.stderr)
        return EXIT_USAGE
    except RuntimeError as err:  # a model or solver that failed without a result
        print(f"hpmodel {args.command}: failed: {err}", file=sys.stderr)
        return EXIT_FAILED
    try:
        print_result(args, result)
        sys.stdout.flush()
    except BrokenPipeError:  # the reader (e.g. head) has what it wanted
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return code
    if failure:
        print(f"hpmodel {args.command}: failed: {failure}", file=sys.stderr)
    for line in args.file_errors:
        print(f"hpmodel {args.command}: error: {line}", file=sys.stderr)
    return EXIT_USAGE if args.file_errors else code


if __name__ == "__main__":
    sys.exit(main())
