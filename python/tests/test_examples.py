"""The examples run: the SALib Sobol study and the notebook tour (executed, not just stored)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_the_sobol_study_ranks_the_impact_speed_first():
    pytest.importorskip("SALib")
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / "sobol.py")], capture_output=True, text=True, check=True
    )
    lines = done.stdout.splitlines()
    assert "2560 runs of TL Stream" in lines[0]
    s1 = {line.split()[0]: float(line.split()[1]) for line in lines[2:]}
    assert max(s1, key=s1.get) == "impact.speed_mps"
    assert s1["impact.speed_mps"] > 0.5


def test_the_notebook_tour_executes():
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    pytest.importorskip("matplotlib")
    nb = nbformat.read(EXAMPLES / "tour.ipynb", as_version=4)
    client = nbclient.NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(EXAMPLES)}}
    )
    client.execute()
    outputs = [o for cell in nb.cells if cell.cell_type == "code" for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    html = [o["data"]["text/html"] for o in outputs if "text/html" in o.get("data", {})]
    assert any("<svg" in h and "PASS" in h for h in html), "the result's display"
    assert any(o.get("data", {}).get("image/png") for o in outputs), "a matplotlib figure"
