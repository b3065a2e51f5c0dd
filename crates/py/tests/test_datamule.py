"""The Python package against the installed wheel (run by contrib/python/ci.sh)."""

import copy
import json
from pathlib import Path

import pytest

import datamule

ROOT = Path(__file__).resolve().parents[3]
PAPER = ROOT / "scenarios" / "paper.ron"


@pytest.fixture(scope="module")
def small():
    """A small generated scenario: 12 sensor nodes, 3 obstacles, 2 start nodes."""
    return datamule.generate(nodes=12, obstacles=3, start_nodes=2, seed=1, field=120.0)


@pytest.fixture(scope="module")
def small_plan(small):
    return datamule.plan(small, k=2, preset="paper", seed=2)


def test_the_package_is_the_installed_wheel():
    # ci.sh runs pytest outside the source tree: the module must come from site-packages.
    assert "site-packages" in datamule.__file__
    assert datamule.__version__.count(".") == 2


def test_generate_follows_the_counts(small):
    assert len(small["sensors"]) == 12
    assert len(small["obstacles"]) == 3
    assert len(small["agents"]) == 2
    assert small["field"]["width"] == 120.0
    assert len({node["id"] for node in small["sensors"]}) == 12


def test_generated_plan_visits_every_node_once_and_verifies(small, small_plan):
    assert small_plan["format"] == "datamule-plan"
    assert len(small_plan["agents"]) == 2
    visited = [visit["node"] for agent in small_plan["agents"] for visit in agent["visits"]]
    assert sorted(visited) == sorted(node["id"] for node in small["sensors"])
    full = max(agent["t_full"] for agent in small_plan["agents"])
    assert small_plan["metrics"]["full_time"] == full
    assert datamule.verify(small_plan) == []
    assert datamule.verify(small_plan, scenario=small) == []


def test_paper_plan_k3_verifies_from_a_path():
    plan = datamule.plan(PAPER, k=3, preset="paper", seed=2)
    assert len(plan["agents"]) == 3
    assert datamule.verify(plan, scenario=str(PAPER)) == []
    # The same plan as JSON text and as a file both read back as the same plan.
    assert datamule.verify(json.dumps(plan)) == []


def test_same_seed_gives_equal_plans(small, small_plan):
    again = datamule.plan(copy.deepcopy(small), k=2, preset="paper", seed=2)
    assert again == small_plan
    assert json.dumps(again, sort_keys=True) == json.dumps(small_plan, sort_keys=True)


def test_scenario_as_dict_text_and_path_plan_alike(tmp_path, small, small_plan):
    path = tmp_path / "small.json"
    path.write_text(json.dumps(small))
    from_path = datamule.plan(path, k=2, preset="paper", seed=2)
    from_text = datamule.plan(path.read_text(), k=2, preset="paper", seed=2)
    assert from_path == small_plan
    assert from_text == small_plan
    assert datamule.load_scenario(path) == small


def test_load_scenario_fills_the_defaults_and_matches_the_plan_copy():
    loaded = datamule.load_scenario(PAPER)
    assert len(loaded["sensors"]) == 40
    assert loaded == datamule.load_scenario(str(PAPER))
    text_plan = datamule.plan(datamule.PAPER_SCENARIO, k=2, seed=5)
    assert text_plan["scenario"] == loaded


def test_a_broken_plan_has_violations(small_plan):
    broken = copy.deepcopy(small_plan)
    dropped = broken["agents"][0]["visits"].pop()
    broken["agents"][0]["sequence"].pop()
    violations = datamule.verify(broken)
    assert violations, "a plan with a node left out must not be viable"
    assert any(dropped["node"] in message for message in violations)


def test_plan_for_another_scenario_is_that_one_mismatch(small_plan):
    other = datamule.generate(nodes=12, obstacles=3, start_nodes=2, seed=7, field=120.0)
    violations = datamule.verify(small_plan, scenario=other)
    assert len(violations) == 1


def test_invalid_scenario_raises_with_the_rust_message(small):
    bad = copy.deepcopy(small)
    bad["sensors"][2]["data"] = -1.0
    node = bad["sensors"][2]["id"]
    with pytest.raises(datamule.DatamuleError) as caught:
        datamule.plan(bad, k=2)
    assert isinstance(caught.value, ValueError)
    assert "problem" in str(caught.value)
    assert node in str(caught.value)


def test_improved_settings_travel_in_the_scenario_and_are_checked(small):
    tuned = copy.deepcopy(small)
    tuned["solver"]["effort"] = 2
    tuned["solver"]["never_worse_in"] = "full_time"
    plan = datamule.plan(tuned, k=2, preset="improved", seed=2)
    assert datamule.verify(plan) == []
    assert plan["scenario"]["solver"]["effort"] == 2
    assert plan["scenario"]["solver"]["never_worse_in"] == "full_time"
    tuned["solver"]["effort"] = 0
    with pytest.raises(datamule.DatamuleError, match=r"effort = 0 is out of range"):
        datamule.plan(tuned, k=2, preset="improved")


def test_bad_text_names_line_and_column():
    with pytest.raises(datamule.DatamuleError, match=r"<text>:2:\d+"):
        datamule.plan("(\n  field: nonsense,\n)")


def test_too_many_agents_and_unknown_preset_raise(small):
    with pytest.raises(datamule.DatamuleError, match="only 2 start nodes"):
        datamule.plan(small, k=3)
    with pytest.raises(datamule.DatamuleError, match="unknown preset `fast`"):
        datamule.plan(small, k=2, preset="fast")
    with pytest.raises(datamule.DatamuleError, match="cannot generate"):
        datamule.generate(nodes=1, start_nodes=2)


def test_missing_file_raises_os_error_naming_it(tmp_path):
    missing = tmp_path / "nowhere.ron"
    with pytest.raises(FileNotFoundError) as caught:
        datamule.load_scenario(missing)
    assert caught.value.filename == str(missing)
    assert "cannot read" in str(caught.value)
    with pytest.raises(FileNotFoundError):
        datamule.verify(tmp_path / "nowhere.json")


def test_not_a_plan_raises(small):
    with pytest.raises(datamule.DatamuleError, match=r"<dict>:1:\d+: unknown field `name`"):
        datamule.verify(small)


@pytest.mark.parametrize("doc", ["README.md", "docs/python.md", "crates/py/README.md"])
def test_the_documented_examples_run(doc, monkeypatch, capsys):
    text = (ROOT / doc).read_text()
    blocks = [block.split("```", 1)[0] for block in text.split("```python\n")[1:]]
    assert blocks, f"{doc} has no Python example"
    monkeypatch.chdir(ROOT)  # the examples name files relative to the repository
    for block in blocks:
        exec(compile(block, doc, "exec"), {})
    assert capsys.readouterr().out.strip(), f"{doc}'s example printed nothing"


def test_simulate_reproduces_the_plan_without_errors_and_is_deterministic(small_plan):
    exact = datamule.simulate(small_plan, runs=3)
    assert exact["runs"] == 3 and exact["runs_all_data"] == 3 and exact["visits_short"] == 0
    assert abs(exact["mission_time"]["max"] - small_plan["metrics"]["full_time"]) < 1e-6
    late = dict(runs=40, start_delay=1.0, speed_error=1.0, seed=3)
    reactive = datamule.simulate(small_plan, policy="reactive", **late)
    assert reactive["runs_all_data"] == 40
    assert datamule.simulate(small_plan, policy="reactive", **late) == reactive
    with pytest.raises(datamule.DatamuleError, match="unknown policy"):
        datamule.simulate(small_plan, policy="hopeful")
    with pytest.raises(datamule.DatamuleError, match="number of runs must be at least 1"):
        datamule.simulate(small_plan, runs=0)


def test_a_plan_with_time_buffers_survives_the_errors_it_was_made_for(small):
    buffered = datamule.plan(small, k=2, preset="paper", seed=2,
                             start_delay_tolerance=1.0, speed_tolerance=0.01)
    assert buffered["timing"] == {"start_delay_tolerance": 1.0, "speed_tolerance": 0.01,
                                  "residual": 0.1}
    assert all(v["buffer"]["late"] >= 0.0 for a in buffered["agents"] for v in a["visits"])
    assert datamule.verify(buffered) == []
    errors = dict(runs=100, start_delay=1.0, speed_error=1.0, seed=5, policy="resync")
    survived = datamule.simulate(buffered, **errors)
    assert survived["runs_all_data"] == 100 and survived["separation_violations"] == 0
    plain = datamule.plan(small, k=2, preset="paper", seed=2)
    assert "timing" not in plain
    # Without buffers the same errors are not taken out: the robots drift further off their
    # timetables and come too close.
    drifted = datamule.simulate(plain, **errors)
    assert drifted["max_arrival_offset"] > survived["max_arrival_offset"]
    assert drifted["separation_violations"] > 0
    with pytest.raises(datamule.DatamuleError, match="speed_tolerance"):
        datamule.plan(small, k=2, speed_tolerance=0.7)


def test_export_gives_the_cli_formats_as_bytes(small_plan):
    files = datamule.export(small_plan, "waypoints", stem="small", origin=(51.98, 5.66))
    assert sorted(files) == ["small-robot1.waypoints", "small-robot2.waypoints"]
    lines = files["small-robot1.waypoints"].decode().splitlines()
    assert lines[0] == "QGC WPL 110" and len(lines) > 3
    plans = datamule.export(small_plan, "qgc-plan", stem="small", origin=(51.98, 5.66))
    assert sorted(plans) == ["small-robot1.plan", "small-robot2.plan"]
    assert json.loads(plans["small-robot1.plan"])["fileType"] == "Plan"
    # Without a geographic reference or an origin, a clear error.
    with pytest.raises(datamule.DatamuleError, match="origin"):
        datamule.export(small_plan, "waypoints")
    with pytest.raises(datamule.DatamuleError, match="unknown format"):
        datamule.export(small_plan, "kml", origin=(0.0, 0.0))


def test_replan_a_late_robot_and_an_added_node_then_a_lost_robot(small_plan):
    at = round(small_plan["metrics"]["full_time"] / 4, 1)
    added = [{"id": "NEW", "center": [60.0, 60.0], "radius": 5.0, "rotation": "ccw"}]
    replanned = datamule.replan(small_plan, at=at, late={2: 1.0}, added=added)
    assert replanned["version"] == 2 and datamule.verify(replanned) == []
    info = replanned["replan"]
    assert info["at"] == at and [r["late"] for r in info["restarts"]] == [0.0, 1.0]
    visits = [v["node"] for a in replanned["agents"] for v in a["visits"]]
    assert visits.count("NEW") == 1 and sorted(visits) == sorted(set(visits))
    lost = datamule.replan(small_plan, at=at, lost=[1])
    assert datamule.verify(lost) == [] and len(lost["agents"]) == 1
    assert lost["replan"]["lost"][0]["agent"] == 0  # JSON indices are 0-based
    with pytest.raises(datamule.DatamuleError, match="robot 3: the plan has robots 1 to 2"):
        datamule.replan(small_plan, at=at, lost=[3])
