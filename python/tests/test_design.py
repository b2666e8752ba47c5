"""`airbag.Design`: reading, writing, setting by path; presets and the parameter table."""

from __future__ import annotations

import pickle

import pytest

import airbag
from conftest import PRESETS, run_cli


def test_presets_are_the_clis(cli):
    names = list(airbag.presets())
    assert names == run_cli(cli, "presets").split()
    assert names[0] == "tl-stream.ron"
    assert airbag.preset("tl-stream") == airbag.preset("tl-stream.ron")
    assert airbag.preset("tl-stream") == airbag.load(PRESETS / "tl-stream.ron")
    assert airbag.Design() == airbag.preset("tl-stream")
    with pytest.raises(KeyError, match="tl-stream.ron"):
        airbag.preset("no-such-preset")


@pytest.mark.parametrize("name", ["tl-stream.ron", "tl-stream-drift.ron", "lee-1991-box.ron"])
def test_ron_json_dict_and_pickle_round_trip(name, cli):
    d = airbag.preset(name)
    assert airbag.Design.from_ron(d.to_ron()) == d
    assert airbag.Design.from_json(d.to_json()) == d
    assert airbag.Design.from_dict(d.to_dict()) == d
    assert pickle.loads(pickle.dumps(d)) == d
    assert airbag.Design.from_ron(run_cli(cli, "presets", name)) == d


def test_set_returns_a_new_design_and_leaves_the_old_one():
    d = airbag.preset("tl-stream-2524")
    e = d.set("bags[0].vents[1].max_area_m2", 0.3)
    assert e.get("bags[0].vents[1].max_area_m2") == [0.3]
    assert d.get("bags[0].vents[1].max_area_m2") != [0.3]
    assert e != d
    all_lids = d.set("bags[*].vents[lid].min_pressure_pa", 5000.0)
    assert all_lids.get("bags[*].vents[lid].min_pressure_pa") == [5000.0] * 3
    both = d.update({"payload.mass_kg": 500.0, "impact.speed_mps": 11.0})
    assert both.get("payload.mass_kg") == [500.0] and both.get("impact.speed_mps") == [11.0]
    cd = d.set("bags[*].vents[*].discharge", 0.75)
    assert set(cd.get("bags[*].vents[*].discharge")) == {0.75}


def test_design_attributes():
    d = airbag.preset("tl-stream")
    assert d.name == "TL Stream"
    assert d.bags == ["main", "left-wing", "right-wing"]
    assert not d.rigid_body and airbag.preset("tl-stream-drift").rigid_body
    assert "3 bags" in repr(d)
    assert d.description


def test_the_parameter_table_lists_paths_with_units():
    table = airbag.parameters()
    by_path = {row["path"]: row for row in table}
    assert by_path["payload.mass_kg"]["unit"] == "kg"
    assert "bags[B].vents[V].area_m2" in by_path
    assert all({"path", "label", "unit", "min", "max", "description"} <= set(r) for r in table)
