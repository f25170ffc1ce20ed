"""The documentation: the CLI reference is the parser's, and every link between the pages leads somewhere."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from hpmodel.cli import reference

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
#: a markdown link or image: [text](target) or [text](target "title")
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
#: a page of docs/ named in code, as the prose names files: `docs/NAME.md`
NAMED = re.compile(r"`(docs/[\w.-]+\.md)(#[\w-]+)?`")


def test_cli_reference_is_the_parsers():
    """docs/cli.md is what the parser renders now (a changed option, help or default changes it)."""
    page = (ROOT / "docs" / "cli.md").read_text(encoding="utf-8")
    assert page == reference.render(), f"docs/cli.md is stale: run `{reference.COMMAND}`"


def test_cli_reference_lists_every_command_and_option():
    """Every command and sub-command of the parser has a section, every option of each a line."""
    text = reference.render()
    top = reference.cli.parser()
    for name, command in reference.subcommands(top).items():
        for sub, parser in {
            name: command,
            **{f"{name} {s}": p for s, p in reference.subcommands(command).items()},
        }.items():
            assert f"### `hpmodel {sub}`" in text
            for action in reference.arguments(parser):
                assert reference.option_line(action).split(":")[0] in text


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation but hyphens and underscores dropped, spaces hyphens."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def _anchors(page: Path) -> set[str]:
    text = re.sub(r"```.*?```", "", page.read_text(encoding="utf-8"), flags=re.S)
    return {_slug(m.group(1)) for m in re.finditer(r"^#+\s+(.*)$", text, flags=re.M)}


def _targets(page: Path) -> list[tuple[str, str]]:
    """(file, anchor) of every relative link of ``page`` and every `docs/NAME.md` it names, relative to the
    repository root (the page's own file where a link is an anchor alone)."""
    text = page.read_text(encoding="utf-8")
    here = page.parent.relative_to(ROOT)
    out = []
    for target in LINK.findall(text):
        if re.match(r"[a-z]+:", target):  # http:, https:, mailto:
            continue
        path, _, anchor = target.partition("#")
        file = (here / path).as_posix() if path else page.relative_to(ROOT).as_posix()
        out.append((file, anchor))
    out += [(path, anchor.lstrip("#")) for path, anchor in NAMED.findall(text)]
    return out


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_links_lead_to_existing_files_and_headings(page):
    """Each relative link and named docs page of README.md and docs/*.md exists, and so does its anchor."""
    missing = []
    for file, anchor in _targets(page):
        target = (ROOT / file).resolve()
        if not target.exists():
            missing.append(f"{file} (no such file)")
        elif anchor and target.suffix == ".md" and anchor not in _anchors(target):
            missing.append(f"{file}#{anchor} (no such heading)")
    assert not missing, f"{page.relative_to(ROOT)} links to: " + ", ".join(missing)
