"""Every notebook executes top to bottom (jupytext percent format, run by nbclient)."""

from pathlib import Path

import jupytext
import nbclient
import pytest

ROOT = Path(__file__).resolve().parents[2]
#: the notebooks that execute in under 10 s (--durations); the others are out of the quick run
QUICK = {"01_static_properties"}
NOTEBOOKS = [
    pytest.param(p, id=p.stem, marks=() if p.stem in QUICK else pytest.mark.slow)
    for p in sorted((ROOT / "notebooks").glob("*.py"))
]


@pytest.mark.parametrize("path", NOTEBOOKS)
def test_notebook_executes(path):
    nb = jupytext.read(path)
    client = nbclient.NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(ROOT)}}
    )
    client.execute()
    errors = [o for cell in nb.cells for o in cell.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors
    assert sum(len(cell.get("outputs", [])) for cell in nb.cells) >= 5  # tables printed, figures drawn
