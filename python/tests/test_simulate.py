"""`airbag.simulate` against `airbag simulate --json` and `--csv`, and the result's display."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import airbag
from conftest import PRESETS, bits, cli_json, flatten, preset_names, run_cli


@pytest.mark.parametrize("name", preset_names())
def test_every_preset_summary_equals_the_cli_json_to_the_bit(cli, name):
    result = airbag.simulate(airbag.load(PRESETS / name))
    printed = cli_json(cli, "simulate", str(PRESETS / name), "--json")
    flat = flatten(printed)
    # The JSON leaves out the end speed, the magnitude of the end velocity it prints.
    flat["end_speed_mps"] = abs(flat["end_velocity_mps"])
    for key, value in result.summary.items():
        assert key in flat, f"{key} is not in simulate --json"
        assert bits(value) == bits(flat[key]), key
    # Every top-level number or flag of the JSON is in the summary.
    for key, value in printed.items():
        if isinstance(value, (bool, int, float)):
            assert key in result.summary, key
    assert result.passed == printed["passes"]
    assert result.warnings == printed["warnings"]
    assert result.end_reason == printed["end_reason"]
    assert [c._asdict() for c in result.checks] == printed["checks"]
    assert result.name == printed["name"]


def test_the_summary_carries_units_and_reads_like_a_dict():
    r = airbag.simulate(airbag.preset("tl-stream"))
    assert r.units["peak_g"] == "g"
    assert r.units["peak_pressure_pa"] == "Pa"
    assert r.units["end_velocity_mps"] == "m/s"
    assert r.units["checks[max_g].limit"] == "g"
    assert r.units["work_ratio"] == "–"
    assert r.units["passes"] == "–"
    assert set(r.units) == set(r.summary) == set(r.labels)
    assert r.labels["peak_g"] == "Peak deceleration n_max"
    assert r.labels["bags[0].peak_pressure_pa"] == "Peak pressure (main)"
    assert all(isinstance(v, float) for v in r.summary.values())
    assert r["peak_g"] == r.summary["peak_g"]
    assert r.summary["passes"] == (1.0 if r.passed else 0.0)
    assert r.trace is None
    with pytest.raises(ValueError, match="trace=True"):
        r.to_pandas()


@pytest.mark.parametrize("name", ["tl-stream-2509-dynamic-lid.ron", "tl-stream-canopy-drag.ron"])
def test_trace_columns_equal_the_cli_csv(cli, tmp_path, name):
    out = tmp_path / "trace.csv"
    run_cli(cli, "simulate", str(PRESETS / name), "--csv", str(out))
    lines = out.read_text().splitlines()
    rows = [[float(v) for v in line.split(",")] for line in lines[1:]]
    header = lines[0].split(",")
    trace = airbag.simulate(airbag.load(PRESETS / name), trace=True).trace
    assert len(trace) == len(header)
    for j, (key, title) in enumerate(zip(trace, header)):
        unit = trace.units[key]
        assert (f"[{unit}]" in title) if unit else ("regime" in title), (key, title)
        column = [row[j] for row in rows]
        assert [bits(v) for v in trace[key]] == [bits(v) for v in column], key
    assert trace["time_s"][0] == 0.0
    if "landing" in name or "canopy" in name:
        for key in ("pitch_deg", "seats[0].acceleration_g", "points[0].clearance_m", "canopy.force_n"):
            assert key in trace


def test_trace_keys_are_in_the_summary_style():
    tr = airbag.simulate(airbag.preset("tl-stream"), trace=True).trace
    for key in (
        "time_s",
        "height_m",
        "velocity_mps",
        "acceleration_g",
        "bags[0].gauge_pressure_pa",
        "bags[2].vents[1].mass_flow_kgps",
    ):
        assert isinstance(tr[key], np.ndarray) and tr[key].ndim == 1
    assert tr.labels["bags[0].gauge_pressure_pa"] == "main gauge pressure"
    with pytest.raises(KeyError, match="time_s"):
        tr["pressure"]
    with pytest.raises(ValueError):
        tr["time_s"][0] = 1.0  # read-only


def test_to_pandas_gives_the_trace_as_a_frame():
    pd = pytest.importorskip("pandas")
    r = airbag.simulate(airbag.preset("lee-1991-box"), trace=True)
    frame = r.to_pandas()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == list(r.trace)
    assert len(frame) == len(r.trace["time_s"])


def test_notebook_display_shows_the_verdict_the_checks_and_the_curves():
    ok = airbag.simulate(airbag.preset("tl-stream"), trace=True)
    page = ok._repr_html_()
    assert "PASS" in page and "peak deceleration" in page
    assert page.count("<svg") == 2 and "<polyline" in page
    assert "gauge pressure" in page and "main" in page
    bad = airbag.simulate(airbag.preset("tl-stream").set("impact.speed_mps", 16.0))
    page = bad._repr_html_()
    assert "FAIL" in page and "<svg" not in page and "trace=True" in page
    assert "FAIL" in repr(bad)


def test_rigid_body_summary_has_the_landing_keys():
    r = airbag.simulate(airbag.preset("tl-stream-drift"))
    for key in ("max_pitch_deg", "seat_peak_g", "slide_m", "tipped_over", "seats[0].peak_g"):
        assert key in r.summary, key
    assert r.units["max_pitch_deg"] == "°"


def test_the_output_table_names_every_summary_key():
    table = airbag.outputs()
    generic = {row["key"]: row for row in table}
    assert generic["peak_g"]["unit"] == "g" and generic["peak_g"]["json"]
    assert generic["bags[B].vents[V].burst_time_s"]["scope"] == "vent"
    assert generic["dri"]["needs"] == "trace" and generic["max_pitch_deg"]["needs"] == "landing"
    assert all(row["label"] and row["description"] for row in table)
    import re

    for name in ("tl-stream", "tl-stream-drift"):
        r = airbag.simulate(airbag.preset(name))
        for key in r.summary:
            g = re.sub(r"^bags\[\d+\]", "bags[B]", key)
            g = re.sub(r"vents\[\d+\]", "vents[V]", g)
            g = re.sub(r"^seats\[\d+\]", "seats[S]", g)
            g = re.sub(r"^checks\[[a-z_]+\]", "checks[K]", g)
            assert g in generic, key
            if generic[g]["scope"] != "check":
                assert r.units[key] == generic[g]["unit"], key
