"""Shared fixtures: the repository, and the `airbag` command line the package is checked
against (the binary named by AIRBAG_CLI, else the workspace's debug build, built if needed)."""

from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path
from typing import Any, Dict, List

import pytest

REPO = Path(__file__).resolve().parents[2]
PRESETS = REPO / "presets"


@pytest.fixture(scope="session")
def cli() -> str:
    given = os.environ.get("AIRBAG_CLI")
    if given:
        return given
    subprocess.run(["cargo", "build", "-q", "-p", "airbag-cli"], cwd=REPO, check=True)
    return str(REPO / "target" / "debug" / "airbag")


def run_cli(cli: str, *args: str) -> str:
    """The command's standard output (it must succeed)."""
    done = subprocess.run([cli, *args], cwd=REPO, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done.stdout


def cli_json(cli: str, *args: str) -> Any:
    return json.loads(run_cli(cli, *args))


def bits(x: float) -> str:
    """A float's exact value (NaNs all alike), for bit-for-bit comparisons."""
    return "nan" if math.isnan(x) else float(x).hex()


def flatten(v: Any, prefix: str = "", out: Dict[str, float] = None) -> Dict[str, float]:
    """Every number of a `simulate --json` object by the summary's key: nested objects as
    `a.b`, lists as `bags[0].…`, checks by their key (`checks[max_g].value`); booleans 1/0,
    null NaN."""
    if out is None:
        out = {}
    if isinstance(v, dict):
        for k, x in v.items():
            flatten(x, f"{prefix}.{k}" if prefix else k, out)
    elif isinstance(v, list):
        for i, x in enumerate(v):
            tag = x["key"] if prefix == "checks" and isinstance(x, dict) else i
            flatten(x, f"{prefix}[{tag}]", out)
    elif isinstance(v, bool):
        out[prefix] = 1.0 if v else 0.0
    elif isinstance(v, (int, float)):
        out[prefix] = float(v)
    elif v is None:
        out[prefix] = math.nan
    return out


def preset_names() -> List[str]:
    import airbag

    return list(airbag.presets())
