"""Sweeps, dispersions, landing envelopes and budgets against the command line's."""

from __future__ import annotations

import json
from csv import DictReader

import numpy as np
import pytest

import airbag
from conftest import PRESETS, bits, cli_json, run_cli

DISPERSION = PRESETS / "tl-stream-dispersion.ron"


def without_elapsed(report):
    report = dict(report)
    report.pop("elapsed_s", None)
    return report


def test_dispersion_is_reproducible_and_equals_the_cli(cli):
    one = airbag.dispersion(DISPERSION, samples=48, seed=7, threads=1)
    two = airbag.dispersion(DISPERSION, samples=48, seed=7, threads=2)
    assert one.report == two.report
    assert one.inputs.tobytes() == two.inputs.tobytes()
    for k in one.outputs:
        assert [bits(v) for v in one.outputs[k]] == [bits(v) for v in two.outputs[k]], k
    printed = cli_json(cli, "dispersion", str(DISPERSION), "--samples", "48", "--seed", "7", "--json")
    assert one.report == without_elapsed(printed)
    other = airbag.dispersion(DISPERSION, samples=48, seed=8)
    assert other.inputs.tobytes() != one.inputs.tobytes()
    assert one.inputs.shape == (48, 4) and one.paths[0] == "impact.speed_mps"
    assert set(one.failed) == {c["key"] for c in one.report["criteria"]} - {"all"}
    assert 0.0 <= one.probability["all"] <= 1.0
    assert one.units["peak_g"] == "g"
    frame = pytest.importorskip("pandas") and one.to_pandas()
    assert len(frame) == 48 and "peak_g" in frame and "impact.speed_mps" in frame


def test_a_dispersion_from_a_dict_with_a_design():
    spec = {
        "parameters": [
            {"path": "payload.mass_kg", "distribution": {"Uniform": {"lower": 500.0, "upper": 600.0}}}
        ],
        "samples": 16,
        "seed": 3,
    }
    d = airbag.dispersion(spec, airbag.preset("lee-1991-box"))
    assert len(d) == 16 and (d.status == "ran").all()
    assert ((d.inputs >= 500.0) & (d.inputs <= 600.0)).all()


def test_sweep_equals_the_cli_sweep(cli, tmp_path):
    spec = tmp_path / "sweep.ron"
    spec.write_text(
        f"""(
    name: "vent area and lid pressure",
    design: Some("{PRESETS / 'tl-stream.ron'}"),
    parameters: [
        (path: "bags[*].vents[lid].open_pressure_pa", values: Range(lower: 9000.0, upper: 13000.0, points: 3)),
        (path: "bags[*].vents[burst].area_m2", values: List([0.1, 0.3, 0.5, 0.7]), split: Proportional),
    ],
)"""
    )
    s = airbag.sweep(spec)
    printed = cli_json(cli, "sweep", str(spec), "--json")
    assert s.total == s.evaluated == len(s) == 12
    assert s.values.shape == (12, 2)
    assert list(s.values[1]) == [9000.0, 0.3]  # the last parameter varies fastest
    csv = tmp_path / "sweep.csv"
    run_cli(cli, "sweep", str(spec), "--csv", str(csv))
    with csv.open(newline="") as f:
        rows = list(DictReader(f))
    # The columns: index, the paths, status, objective, each kept output as `key [unit]` of
    # the output table, the flags and the error.
    outputs = {k: f"{k} [{u}]" for k, u in s.units.items() if k != "objective"}
    assert list(rows[0])[: 3 + len(s.paths) + len(outputs)] == ["index", *s.paths, "status", "objective", *outputs.values()]
    assert list(s.outputs) == [*outputs, "objective"]
    assert len(rows) == len(s)
    for i, row in enumerate(rows):
        assert int(row["index"]) == i
        assert [float(row[p]) for p in s.paths] == list(s.values[i])
        assert row["status"] == s.status[i]
        if row["status"] == "ran":
            for key, column in [*outputs.items(), ("objective", "objective")]:
                assert bits(float(row[column])) == bits(s.outputs[key][i]), key
            for flag in ("valid", "passes", "oscillating"):
                assert (row[flag] == "true") == bool(getattr(s, flag)[i]), flag
    assert s.valid_count == sum(1 for r in rows if r["valid"] == "true")
    assert s.units["peak_g"] == "g" and s.units["objective"] == "J"
    assert json.dumps(printed)  # the CLI's JSON parses
    if s.best:
        assert s.valid[s.best].all()
        assert list(s.outputs["objective"][s.best]) == sorted(s.outputs["objective"][s.best], reverse=True)
    frame = pytest.importorskip("pandas") and s.to_pandas()
    assert list(frame.columns[:2]) == s.paths and len(frame) == 12


def test_landing_envelope_equals_the_cli(cli):
    d = airbag.preset("tl-stream-level")
    env = airbag.landing_envelope(d, directions_deg=[0.0, 90.0], max_speed_mps=2.0, scan_step_mps=1.0, tolerance_mps=0.25)
    printed = cli_json(
        cli,
        "landing-envelope",
        str(PRESETS / "tl-stream-level.ron"),
        "--directions",
        "0,90",
        "--max-speed",
        "2",
        "--scan-step",
        "1",
        "--tolerance",
        "0.25",
        "--json",
    )
    assert dict(env) == without_elapsed(printed)
    assert [r["direction_deg"] for r in env["directions"]] == [0.0, 90.0]
    frame = pytest.importorskip("pandas") and env.to_pandas()
    assert len(frame) == 2


def test_budget_equals_the_cli(cli):
    b = airbag.budget(airbag.preset("tl-stream"))
    assert dict(b) == cli_json(cli, "budget", str(PRESETS / "tl-stream.ron"), "--json")
    assert b["total_mass_kg"] > 0
    frame = pytest.importorskip("pandas") and b.to_pandas()
    assert len(frame) == len(b["items"])
