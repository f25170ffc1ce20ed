"""The command-line reference, rendered from the parser itself (:func:`hpmodel.cli.parser`).

``python -m hpmodel.cli.reference [--out docs/cli.md]`` prints or writes it: every command of every command
group (:data:`hpmodel.cli.GROUPS`, in their order), its help, and every option with its value, choices,
default and help. The options several commands share (the parent parsers of :mod:`hpmodel.cli.options`)
are listed once, and each command names the sets it takes. The markdown is built here, not by argparse's
help formatter, so it does not depend on the terminal's width; ``tests/cli/test_docs.py`` fails when
``docs/cli.md`` differs from it.
"""

from __future__ import annotations

import argparse
import re
import sys

from hpmodel import cli, files
from hpmodel.cli import options

__all__ = ["arguments", "COMMAND", "main", "option_line", "render", "SHARED", "subcommands"]

#: the shared option sets, by the title the reference gives them, with the parser that holds each
SHARED = {
    "Options every command takes": options.common_parser,
    "Valve options": options.valve_parser,
    "Assumption options": options.assumption_parser,
}

#: how to write the reference, named at its top
COMMAND = "python -m hpmodel.cli.reference --out docs/cli.md"


def subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    """A parser's sub-commands by name, in the order they were added (none for a leaf command)."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _helps(parser: argparse.ArgumentParser) -> dict[str, str]:
    """The one-line help each sub-command of ``parser`` was added with."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return {choice.dest: choice.help or "" for choice in action._choices_actions}
    return {}


def arguments(parser: argparse.ArgumentParser) -> list[argparse.Action]:
    """A parser's own arguments: neither ``--help`` nor the sub-command choice."""
    return [
        a
        for a in parser._actions
        if not isinstance(a, (argparse._HelpAction, argparse._SubParsersAction)) and a.help != argparse.SUPPRESS
    ]


def _key(action: argparse.Action) -> tuple:
    """What identifies an option across parsers: its option strings and help."""
    return tuple(action.option_strings), action.help


def option_line(action: argparse.Action) -> str:
    """One option or positional argument as a markdown list item.

    Parameters
    ----------
    action : argparse.Action
        The argument as the parser holds it.

    Returns
    -------
    str
        ``- `--name VALUE`, `--alias`: help (choices, default, required, repeatable)``.
    """
    takes_value = action.nargs != 0
    value = action.metavar or (action.dest.upper() if action.option_strings else action.dest)
    if action.choices is not None and action.metavar is None:
        value = "{" + ",".join(str(c) for c in action.choices) + "}"
    names = action.option_strings or [value]
    first = names[0] + (f" {value}" if takes_value and action.option_strings else "")
    if action.nargs == "?":
        first = f"{names[0]} [{value}]"
    spelled = ", ".join([f"`{first}`", *(f"`{n}`" for n in names[1:])])
    notes = []
    if action.choices is not None and action.metavar is not None:
        notes.append("one of " + ", ".join(f"`{c}`" for c in action.choices))
    if action.required and action.option_strings:
        notes.append("required")
    text = _markdown(_expanded(action))
    if isinstance(action, argparse._AppendAction) and "repeatable" not in text:
        notes.append("repeatable")
    if action.nargs == "?" and action.const is not None:
        notes.append(f"`{action.const}` when given without a value")
    if (
        takes_value
        and action.default not in (None, argparse.SUPPRESS)
        and action.option_strings
        and "default" not in text
    ):
        notes.append(f"default `{action.default}`")
    return " ".join(filter(None, [f"- {spelled}:", text, f"({'; '.join(notes)})" if notes else ""]))


def _expanded(action: argparse.Action) -> str:
    """An action's help as ``--help`` prints it: its ``%(name)s`` fields filled in and ``%%`` a ``%``."""
    fields = {k: v for k, v in vars(action).items() if v is not argparse.SUPPRESS}
    return ((action.help or "") % fields).strip()


def _markdown(text: str) -> str:
    """ReStructuredText's inline literals (double backquotes) and roles (``:mod:`x```) as markdown's code."""
    return re.sub(r":\w+:`~?([^`]+)`", r"`\1`", text.replace("``", "`"))


def _command(name: str, help_text: str, parser: argparse.ArgumentParser, shared: dict[str, set]) -> list[str]:
    """A command's section: its help, the shared sets it takes, its own options; then its sub-commands."""
    lines = [f"### `{name}`", ""]
    if help_text:
        lines += [_markdown(help_text[:1].upper() + help_text[1:]).rstrip(".") + ".", ""]
    own = arguments(parser)
    keys = {_key(a) for a in own}
    taken = [title for title, options_ in shared.items() if options_ <= keys]
    if taken:
        lines += ["Takes the " + ", ".join(t[0].lower() + t[1:] for t in taken) + " (above).", ""]
    listed = [a for a in own if not any(_key(a) in shared[t] for t in taken)]
    lines += [option_line(a) for a in listed] + ([""] if listed else [])
    helps = _helps(parser)
    for sub, subparser in subcommands(parser).items():
        lines += _command(f"{name} {sub}", helps.get(sub, ""), subparser, shared)
    return lines


def _group(parser: argparse.ArgumentParser) -> str:
    """The module of the command group that added ``parser`` (the module of its ``run``, or of its
    sub-commands')."""
    run = parser.get_default("run")
    if run is not None:
        return run.__module__
    return next(_group(p) for p in subcommands(parser).values())


def render() -> str:
    """The command-line reference as markdown, from :func:`hpmodel.cli.parser`.

    Returns
    -------
    str
        The whole page: the shared option sets, then each command group (its module's first docstring
        line) with each of its commands and their options, deterministic (no terminal width involved).
    """
    top = cli.parser()
    commands = subcommands(top)
    helps = _helps(top)
    shared = {title: {_key(a) for a in arguments(make())} for title, make in SHARED.items()}
    lines = [
        "# Command-line reference",
        "",
        f"Generated from `hpmodel`'s parser by `{COMMAND}`; do not edit (`tests/cli/test_docs.py` fails when "
        "this page differs from the parser). `hpmodel COMMAND --help` prints the same per command.",
        "",
        _markdown(top.description).rstrip(".") + ".",
        "",
    ]
    for title, make in SHARED.items():
        lines += [f"## {title}", ""] + [option_line(a) for a in arguments(make())] + [""]
    for group in cli.GROUPS:
        summary = _markdown((group.__doc__ or "").strip().splitlines()[0]).rstrip(".")
        lines += [f"## {summary}", "", f"Module `{group.__name__}`.", ""]
        for name, command in commands.items():
            if _group(command) == group.__name__:
                lines += _command(f"hpmodel {name}", helps.get(name, ""), command, shared)
    return "\n".join(lines).rstrip("\n") + "\n"


def main(argv: list[str] | None = None) -> int:
    """Print the reference, or write it atomically to ``--out``; return the exit code."""
    parser = argparse.ArgumentParser(prog="python -m hpmodel.cli.reference", description=__doc__.splitlines()[0])
    parser.add_argument("--out", metavar="FILE.md", help="write the reference there instead of printing it")
    args = parser.parse_args(argv)
    text = render()
    if args.out:
        files.atomic_write(args.out, lambda fh: fh.write(text))
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
