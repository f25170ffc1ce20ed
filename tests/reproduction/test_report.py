"""The reproduction as people read it: report.html in a real browser, report.md, the terminal's summary,
and the figures' legends and thesis points."""

import json

import numpy as np
import pytest

from hpmodel import cli
from hpmodel.thesis import identification
from hpmodel.thesis.reproduce import chapter3, common


@pytest.mark.slow
def test_a_short_reproduction_reads_in_a_browser(tmp_path, capsys, monkeypatch, open_report):
    assert cli.main(["reproduce", "--only", "chapter3", "--out", str(tmp_path), "--quiet"]) == 0
    out = capsys.readouterr().out
    summary = json.loads((tmp_path / "summary.json").read_text())
    headline = f"{summary['reproduced']} of {summary['total']} thesis values reproduced"
    # the terminal: the headline, the section's count and time, where the report is; not every value
    assert out.startswith(headline) and f"report: {tmp_path / 'report.html'}" in out
    assert "{reproduced} of {total}".format(**summary["section_counts"]["chapter3"]) in out
    assert len(out.splitlines()) < 10 and "FDS/FDT" not in out
    # report.md: the headline first, then the sections; each group's count, its notes before its rows
    md = (tmp_path / "report.md").read_text()
    assert md.splitlines()[2].startswith(f"**{headline}**")
    for group, checks in summary["checks"].items():
        ok = sum(c["reproduced"] for c in checks)
        assert f"### {group}: {ok} of {len(checks)} reproduced" in md
    table_3_6 = md[md.index("### Table 3.6:") :]
    assert table_3_6.index("Why not reproduced") < table_3_6.index("**no**")
    assert md.count("**no**") == summary["total"] - summary["reproduced"]
    # the page in Chromium, without JavaScript: no error, nothing fetched, every figure loaded, the headline
    # on the first screen (its screenshot beside the report)
    page = open_report(tmp_path / "report.html")
    assert page["errors"] == [] and page["requests"] == [] and page["scripts"] == 0
    assert [alt for _, alt in page["images"]] == summary["figures"] and all(w > 0 for w, _ in page["images"])
    assert page["headline"] == (headline, True)
    assert (tmp_path / "report.png").stat().st_size > 0
    # --verbose prints every value before the summary
    monkeypatch.setattr(cli.thesis.rp, "reproduce", lambda *args: summary)
    assert cli.main(["reproduce", "--only", "chapter3", "--out", str(tmp_path), "--verbose"]) == 0
    out = capsys.readouterr().out
    assert "FDS/FDT IC-I with valve, v = 0.6 m/s" in out and out.rstrip().splitlines()[-1].startswith("report:")


def test_a_note_names_the_misses_it_covers():
    # a note covers the misses it names; misses are only those not reproduced (Check.ok)
    hit, miss = (common.Check("x", "Table 3.4", 1.0, v, v, 0.1) for v in (1.05, 2.0))
    note = common.Note("erratum", "why", ("3.4",), lambda c: c.item == "x")
    assert note.as_dict([hit, miss]) == {"kind": "erratum", "text": "why", "equations": ["3.4"], "items": ["x"]}


def test_curves_that_look_like_one_are_drawn_once_and_named_together():
    x = np.linspace(0.0, 1.0, 11)
    curves = [
        ("IC-I", "published", x),
        ("IC-I", "derived", x + 1e-4),
        ("IC-II", "published", x),
        ("IC-II", "derived", x + 1e-4),
        ("IC-IIa", "published", np.full(11, np.nan)),
        ("IC-IIa", "derived", 2 * x),
    ]
    groups = common._coinciding(curves)
    # within COINCIDE of the panel's range (0 to 2): one curve for IC-I and IC-II, none for the failed run
    assert [members for members, _ in groups] == [
        [("IC-I", "published"), ("IC-I", "derived"), ("IC-II", "published"), ("IC-II", "derived")],
        [("IC-IIa", "derived")],
    ]
    assert [common._legend(m) for m, _ in groups] == ["IC-I, IC-II (published = derived)", "IC-IIa (derived)"]
    assert (
        common._legend([("A", "published"), ("B", "published"), ("B", "derived")])
        == "A (published), B (published = derived)"
    )
    # a gap apart is another curve
    gap = x.copy()
    gap[3] = np.nan
    assert len(common._coinciding([("a", "published", x), ("b", "published", gap)])) == 2


def test_tables_3_5_and_3_6_are_the_points_of_their_ratio_figures():
    points = chapter3._table_points(identification.TABLE_3_6)
    # Table 3.6: IC-I at 0.3 m/s, FDL/FDT = -0.89; IC-IIa at 0.6 m/s, FDS/FDT = 3.57 (thesis, Table 3.6)
    assert (0.3, -0.89) in points["IC-I, IC-II"]["FDL/FDT"] and (0.6, 3.57) in points["IC-IIa"]["FDS/FDT"]
    assert all(len(p) == 6 for panel in points.values() for p in panel.values())


class _Run:
    """A stand-in for a chapter-4 run: theta_s a half sine of peak -``peak`` rad at 1 s (negative: the
    point takes the run's sign)."""

    def __init__(self, peak):
        self.time = self.dense_time = np.linspace(0.0, 2.0, 401)
        self.dense_series = {"theta_s": -peak * np.sin(np.pi * self.time / 2.0)}

    def __getitem__(self, key):
        return self.dense_series[key]


def test_section_4_3_peaks_are_drawn_where_our_runs_reach_theirs():
    from hpmodel.thesis.reproduce import section_4_3

    runs = {
        (n, m, "none", "lateral"): _Run(0.05)
        for n in ("UC", "UC-RB", "IC-I", "IC-II", "IC-IIa")
        for m in ("published", "derived")
    }
    runs[("IC-IIa", "published", "none", "lateral")] = None  # a failed run: the derived one's time
    points = section_4_3._thesis_points("fig_4_3", runs, {"none": "(a) no valves"})
    # section 4.3.1's peak roll (thesis): UC 0.06, UC-RB 0.05, IC-I 0.027, IC-II 0.031, IC-IIa 0.035 rad,
    # at the stand-in's peak, 1 s, with its sign
    assert points == {
        "(a) no valves": {
            "UC": [(1.0, -0.06)],
            "UC-RB": [(1.0, -0.05)],
            "IC-I": [(1.0, -0.027)],
            "IC-II": [(1.0, -0.031)],
            "IC-IIa": [(1.0, -0.035)],
        }
    }
