"""`airbag.evaluate` against `airbag eval` of the same matrix, and its errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

import airbag
from conftest import PRESETS, bits, run_cli

PATHS = ["impact.speed_mps", "payload.mass_kg", "bags[*].vents[*].discharge"]
OUTPUTS = ["peak_g", "peak_pressure_pa", "work_j", "dri", "end_velocity_mps", "stroke_m"]


def matrix(rows: int) -> np.ndarray:
    rng = np.random.default_rng(29)
    x = np.column_stack(
        [
            rng.uniform(9.0, 13.5, rows),
            rng.uniform(450.0, 620.0, rows),
            rng.uniform(0.7, 0.9, rows),
        ]
    )
    x[7, 1] = -10.0  # an invalid design: a NaN row
    x[11, 2] = 0.0
    return x


def test_200_rows_equal_the_cli_eval_of_the_same_matrix(cli, tmp_path):
    x = matrix(200)
    x_file, y_file = tmp_path / "X.txt", tmp_path / "Y.txt"
    np.savetxt(x_file, x, fmt="%.17e")
    run_cli(
        cli,
        "eval",
        str(PRESETS / "tl-stream.ron"),
        "--input",
        str(x_file),
        "--output",
        str(y_file),
        "--parameters",
        ",".join(PATHS),
        "--responses",
        ",".join(OUTPUTS),
    )
    expected = np.loadtxt(y_file)
    y, reasons = airbag.evaluate(airbag.preset("tl-stream"), PATHS, x, OUTPUTS, errors=True)
    assert y.shape == (200, len(OUTPUTS))
    assert [[bits(v) for v in row] for row in y] == [[bits(v) for v in row] for row in expected]
    assert np.isnan(y[7]).all() and "payload.mass_kg" in reasons[7]
    assert np.isnan(y[11]).all() and "discharge" in reasons[11]
    assert sum(r is not None for r in reasons) == 2


def test_the_result_does_not_depend_on_the_thread_count():
    d = airbag.preset("lee-1991-box")
    x = np.column_stack([np.linspace(500, 700, 24), np.linspace(0.1, 0.15, 24)])
    paths = ["payload.mass_kg", "bags[0].vents[0].area_m2"]
    one = airbag.evaluate(d, paths, x, ["peak_g", "work_j"], threads=1)
    two = airbag.evaluate(d, paths, x, ["peak_g", "work_j"], threads=2)
    assert one.tobytes() == two.tobytes()
    direct = airbag.simulate(d.set("payload.mass_kg", x[5, 0]).set(paths[1], x[5, 1]))
    assert one[5, 0] == direct.summary["peak_g"]
    assert one[5, 1] == direct.summary["work_j"]


def test_nested_keys_flags_and_shapes():
    d = airbag.preset("tl-stream")
    y = airbag.evaluate(d, ["impact.speed_mps"], [10.0, 12.0, 15.0], ["passes", "bags[0].peak_pressure_pa"])
    assert y.shape == (3, 2)
    assert list(y[:, 0]) == [1.0, 1.0, 0.0]
    one = airbag.evaluate(d, ["impact.speed_mps", "payload.mass_kg"], [12.0, 560.0], "peak_g")
    assert one.shape == (1, 1)
    empty = airbag.evaluate(d, ["impact.speed_mps"], np.empty((0, 1)), ["peak_g"])
    assert empty.shape == (0, 1)


def test_a_non_finite_input_is_a_nan_row_with_its_reason():
    y, reasons = airbag.evaluate(
        airbag.preset("lee-1991-box"), ["payload.mass_kg"], [[math.inf], [600.0]], ["peak_g"], errors=True
    )
    assert math.isnan(y[0, 0]) and "not a finite number" in reasons[0]
    assert reasons[1] is None and y[1, 0] > 0


def test_bad_paths_outputs_and_shapes_raise():
    d = airbag.preset("tl-stream")
    with pytest.raises(airbag.DesignError) as e:
        airbag.evaluate(d, ["bags[0].vents[0].colour"], [[1.0]], ["peak_g"])
    assert e.value.problems[0].path == "bags[0].vents[0].colour"
    assert "open_pressure_pa" in e.value.problems[0].message
    with pytest.raises(airbag.DesignError, match="selects no field"):
        airbag.evaluate(d, ["bags[9].shape.radius_m"], [[1.0]], ["peak_g"])
    with pytest.raises(airbag.DesignError, match="landing"):
        airbag.evaluate(d, ["landing.touchdown.drift_speed_mps"], [[1.0]], ["peak_g"])
    with pytest.raises(airbag.OutputError, match="peak_g"):
        airbag.evaluate(d, ["impact.speed_mps"], [[12.0]], ["peak_gee"])
    with pytest.raises(ValueError, match="columns"):
        airbag.evaluate(d, ["impact.speed_mps", "payload.mass_kg"], [[1.0, 2.0, 3.0]], ["peak_g"])
    with pytest.raises(ValueError):
        airbag.evaluate(d, ["impact.speed_mps"], np.zeros((2, 1, 1)), ["peak_g"])
