"""Bad designs, paths and values raise the package's exceptions; nothing panics across the
boundary."""

from __future__ import annotations

import pickle

import pytest

import airbag


def test_a_syntax_error_names_the_source_line_and_column():
    with pytest.raises(airbag.DesignError) as e:
        airbag.Design.from_ron("(\n  name: \"x\",\n  payload: (mass_kg: ),\n)", "mine.ron")
    assert e.value.line == 3 and e.value.column is not None
    assert "mine.ron:3:" in str(e.value)


def test_an_unknown_field_is_a_design_error():
    with pytest.raises(airbag.DesignError, match="colour"):
        airbag.Design.from_json('{"name": "x", "colour": "red"}')
    with pytest.raises(airbag.DesignError):
        airbag.Design.from_dict({"payload": {"mass_kg": "heavy"}})


def test_a_missing_file_is_a_file_not_found_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="nothing.ron"):
        airbag.load(tmp_path / "nothing.ron")
    bad = tmp_path / "bad.ron"
    bad.write_text("(name: 3)")
    with pytest.raises(airbag.DesignError) as e:
        airbag.load(bad)
    assert "bad.ron:1:" in str(e.value)


def test_invalid_designs_list_every_problem_with_its_path():
    d = airbag.preset("tl-stream").set("payload.mass_kg", -5.0).set("bags[0].shape.radius_m", -1.0)
    problems = d.problems()
    paths = [p for p, _ in problems]
    assert "payload.mass_kg" in paths and "bags[0].shape.radius_m" in paths
    with pytest.raises(airbag.DesignError) as e:
        d.validate()
    assert [p.path for p in e.value.problems] == paths
    with pytest.raises(airbag.DesignError) as e:
        airbag.simulate(d)
    assert isinstance(e.value, ValueError)
    assert {p.path for p in e.value.problems} >= {"payload.mass_kg", "bags[0].shape.radius_m"}
    assert airbag.preset("tl-stream").problems() == []


def test_bad_paths_and_values_name_the_path():
    d = airbag.preset("tl-stream")
    with pytest.raises(airbag.DesignError) as e:
        d.set("bags[0].vents[1].colour", 1.0)
    assert e.value.problems[0].path == "bags[0].vents[1].colour"
    assert "known:" in str(e.value) and "max_area_m2" in str(e.value)
    with pytest.raises(airbag.DesignError, match="selects no field"):
        d.set("bags[7].shape.radius_m", 1.0)
    with pytest.raises(airbag.DesignError, match="not a finite number"):
        d.set("payload.mass_kg", float("nan"))
    with pytest.raises(airbag.DesignError, match="landing"):
        d.set("landing.touchdown.drift_speed_mps", 3.0)
    with pytest.raises(airbag.DesignError):
        d.get("payload.weight")


def test_a_failed_run_is_a_simulation_error():
    d = airbag.preset("tl-stream").set("solver.max_steps", 10)
    with pytest.raises(airbag.SimulationError, match="max_steps"):
        airbag.simulate(d)


def test_a_rust_panic_becomes_an_exception_not_a_crash():
    with pytest.raises(airbag.InternalError, match="boom at the boundary"):
        airbag._native._panic_for_test("boom at the boundary")
    assert issubclass(airbag.InternalError, Exception)
    # The module still works afterwards.
    assert airbag.simulate(airbag.preset("lee-1991-box")).summary["peak_g"] > 0


def test_studies_report_bad_specs_and_designs():
    with pytest.raises(airbag.DesignError, match="landing section"):
        airbag.landing_envelope(airbag.preset("tl-stream"))
    with pytest.raises(airbag.StudyError, match="max_speed_mps"):
        airbag.landing_envelope(airbag.preset("tl-stream-level"), max_speed_mps=-1.0)
    spec = {"parameters": [{"path": "payload.colour", "values": {"List": [1.0]}}]}
    with pytest.raises(airbag.StudyError, match="colour"):
        airbag.sweep(spec, airbag.preset("tl-stream"))
    with pytest.raises(airbag.StudyError, match="names no base design"):
        airbag.sweep({"parameters": [{"path": "payload.mass_kg", "values": {"List": [1.0]}}]})
    with pytest.raises(airbag.StudyError, match="samples"):
        airbag.dispersion(
            {"parameters": [{"path": "payload.mass_kg", "distribution": {"Uniform": {"lower": 500, "upper": 600}}}]},
            airbag.preset("tl-stream"),
            samples=0,
        )
    with pytest.raises(airbag.DesignError, match="payload.mass_kg"):
        airbag.budget(airbag.preset("tl-stream").set("payload.mass_kg", -1.0))


def test_exceptions_pickle_for_process_pools():
    try:
        airbag.preset("tl-stream").set("payload.mass_kg", -5.0).validate()
    except airbag.DesignError as e:
        again = pickle.loads(pickle.dumps(e))
        assert again.problems == e.problems and str(again) == str(e)
