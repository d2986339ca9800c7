"""The Python module corridor against the library's own outputs.

Run by ctest (tests/python/CMakeLists.txt) with PYTHONPATH at the built module, CORRIDOR_CLI
at the command line (the CLI comparisons are skipped without it) and CORRIDOR_SOURCE_DIR at the
repository.
"""
import json
import os
import subprocess
import threading
import time

import numpy as np
import pytest

import corridor

SOURCE_DIR = os.environ.get(
    "CORRIDOR_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("CORRIDOR_CLI")
GAP = os.path.join(SOURCE_DIR, "scenarios", "gap.yaml")
needs_cli = pytest.mark.skipif(not CLI, reason="the corridor command line is not built")

# A small world built from Python values: a 90 m x 90 m block, one building across the line.
SMALL = dict(
    name="small-block",
    map={"origin": [-45, -15, 0], "resolution": [3, 3, 3], "size": [31, 31, 11]},
    terrain={"elevation": 0},
    obstacles=[{"box": {"min": [-12, 21, 0], "max": [12, 33, 15]}, "label": "building"}],
    landmarks=[[0, 5, 0]],
    start=[0, -6, 12],
    goal=[0, 60, 12],
)
SMALL_YAML = """
name: small-block
map: {origin: [-45, -15, 0], resolution: [3, 3, 3], size: [31, 31, 11]}
terrain: {elevation: 0}
obstacles:
  - {box: {min: [-12, 21, 0], max: [12, 33, 15]}, label: building}
landmarks: [[0, 5, 0]]
start: [0, -6, 12]
goal: [0, 60, 12]
"""


@pytest.fixture(scope="module")
def gap_session():
    return corridor.Session(corridor.load_scenario(GAP), threads=2)


@pytest.fixture(scope="module")
def gap_plan(gap_session):
    return gap_session.plan(modes="TEST4", execution_model="joint")


@needs_cli
def test_plan_is_the_cli_plan_file(gap_plan, tmp_path):
    out = tmp_path / "gap.json"
    subprocess.run([CLI, "plan", GAP, "--modes", "TEST4", "--execution-model", "joint",
                    "-o", str(out)], check=True, stdout=subprocess.DEVNULL)
    assert gap_plan.to_json() == out.read_text()
    from_file = corridor.read_plan(str(out))
    assert from_file.status == "found"
    assert from_file.cost == gap_plan.cost
    assert len(from_file.nodes) == len(gap_plan.nodes)
    for a, b in zip(from_file.nodes, gap_plan.nodes):
        assert a.index == b.index
        assert (a.navigation, a.guidance) == (b.navigation, b.guidance)
        np.testing.assert_array_equal(a.P, b.P)
        np.testing.assert_array_equal(a.E, b.E)


def test_plan_fields_and_numpy_shapes(gap_plan):
    assert gap_plan.status == "found" and gap_plan.found and gap_plan.message == ""
    assert (gap_plan.scenario, gap_plan.modes, gap_plan.execution_model) == ("gap", "TEST4", "joint")
    assert gap_plan.reason == "reached_goal"
    nodes = gap_plan.nodes
    assert nodes[0].navigation is None and nodes[0].guidance is None and nodes[0].t_s == 0.0
    assert gap_plan.flight_time == nodes[-1].t_s
    # The length is the polyline's: the sum of the node-to-node distances.
    positions = np.array([n.position for n in nodes])
    assert positions.shape == (len(nodes), 3)
    assert gap_plan.length == pytest.approx(
        np.linalg.norm(np.diff(positions, axis=0), axis=1).sum(), rel=1e-12)
    assert gap_plan.cost == gap_plan.smoothed.cost and gap_plan.raw.cost >= gap_plan.cost
    for n in nodes:
        for m in (n.P, n.E):
            assert m.shape == (6, 6) and m.dtype == np.float64
            np.testing.assert_allclose(m, m.T, atol=1e-12 * np.abs(m).max())
            assert np.linalg.eigvalsh(m).min() > -1e-9 * np.abs(m).max()
    # The gap scenario flies along walls: those nodes carry the wall, the others none.
    followed = [n for n in nodes if n.guidance == "wall_following"]
    assert followed and all(n.wall is not None for n in followed)
    assert all(n.wall is None for n in nodes if n.guidance != "wall_following")
    assert np.linalg.norm(followed[0].wall["normal"]) == pytest.approx(1.0)
    # The file's view of the same plan.
    data = json.loads(gap_plan.to_json())
    assert data["smoothed"]["cost_m3"] == gap_plan.cost


def test_plan_files_round_trip(gap_plan, tmp_path):
    path = tmp_path / "plan.json"
    corridor.write_plan(gap_plan, str(path))
    again = corridor.read_plan(str(path))
    assert again.to_json() == gap_plan.to_json()
    assert corridor.exports.plan_json(gap_plan) == gap_plan.to_json()


def bad_scenario(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(SMALL_YAML.replace("resolution: [3, 3, 3]", "resolution: [3, 0, 3]"))
    assert "resolution: [3, 0, 3]" in path.read_text()
    return path


def test_bad_scenario_file_raises_input_error_with_the_readers_message(tmp_path):
    path = bad_scenario(tmp_path)
    with pytest.raises(corridor.InputError) as raised:
        corridor.load_scenario(str(path))
    assert isinstance(raised.value, ValueError) and isinstance(raised.value, corridor.Error)
    message = str(raised.value)
    assert message.startswith(str(path) + ":3:")
    assert "map.resolution" in message or "resolution" in message


@needs_cli
def test_bad_scenario_message_is_the_cli_message(tmp_path):
    path = bad_scenario(tmp_path)
    cli = subprocess.run([CLI, "plan", str(path)], capture_output=True, text=True)
    assert cli.returncode == 1
    with pytest.raises(corridor.InputError) as raised:
        corridor.load_scenario(str(path))
    assert str(raised.value) + "\n" == cli.stderr


def test_missing_file_raises_file_error(tmp_path):
    missing = str(tmp_path / "none.yaml")
    with pytest.raises(corridor.FileError) as raised:
        corridor.load_scenario(missing)
    assert isinstance(raised.value, OSError)
    assert str(raised.value) == missing + ": cannot open: No such file or directory"
    with pytest.raises(OSError, match="cannot open: No such file or directory"):
        corridor.read_plan(missing)
    plan = corridor.plan(corridor.Scenario(**SMALL), modes="TEST1")
    with pytest.raises(corridor.FileError, match="cannot create a temporary file in .*no/such: No such file"):
        corridor.write_plan(plan, str(tmp_path / "no" / "such" / "dir.json"))


def test_bad_options_raise_value_errors():
    scenario = corridor.Scenario(**SMALL)
    with pytest.raises(ValueError, match=r"^modes: "):
        corridor.plan(scenario, modes="TEST9")
    with pytest.raises(ValueError, match=r"^execution_model: expected paper or joint, got 'x'$"):
        corridor.plan(scenario, execution_model="x")
    with pytest.raises(ValueError, match=r"^threads: "):
        corridor.plan(scenario, threads=0)


def test_scenario_built_from_python_is_the_files_scenario():
    built = corridor.Scenario(**SMALL)
    parsed = corridor.parse_scenario(SMALL_YAML, "small.yaml")
    assert (built.name, built.size, built.node_count) == ("small-block", [31, 31, 11], 31 * 31 * 11)
    np.testing.assert_array_equal(built.start, [0, -6, 12])
    assert len(built.boxes) == 1 and built.boxes[0]["label"] == "building"
    np.testing.assert_array_equal(built.boxes[0]["max"], [12, 33, 15])
    plan = corridor.plan(built, modes="TEST4")
    assert plan.status == "found"
    # The nearest nodes of start and goal: ((0 + 45) / 3, (-6 + 15) / 3, 12 / 3) and y (60 + 15) / 3.
    assert plan.nodes[0].index == [15, 3, 4] and plan.nodes[-1].index == [15, 25, 4]
    assert plan.to_json() == corridor.plan(parsed, modes="TEST4").to_json()
    # numpy values are numbers too.
    with_numpy = dict(SMALL, start=np.array([0.0, -6.0, 12.0]))
    assert corridor.plan(corridor.Scenario(**with_numpy), modes="TEST4").to_json() == plan.to_json()


def test_scenario_built_from_python_is_validated():
    with pytest.raises(corridor.InputError, match="bogus"):
        corridor.Scenario(**SMALL, bogus=1)
    with pytest.raises(corridor.InputError, match="size"):
        corridor.Scenario(**dict(SMALL, map=dict(SMALL["map"], size=[21, 0, 9])))
    with pytest.raises(corridor.InputError, match="max-nodes|nodes"):
        corridor.Scenario(**SMALL, max_nodes=100)


def test_occupied_start_is_no_path_and_simulation_refuses_it():
    inside = corridor.Scenario(**dict(SMALL, start=[0, 27, 12]))  # inside the building
    plan = corridor.plan(inside, modes="TEST1")
    assert plan.status == "no_path" and plan.message
    with pytest.raises(corridor.InputError, match="start"):
        corridor.Session(inside).check_endpoints()


def test_gil_is_released_while_planning(gap_session):
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.001)

    worker = threading.Thread(target=count)
    worker.start()
    time.sleep(0.05)
    t0 = time.monotonic()
    gap_session.plan(modes="TEST3", execution_model="paper")
    t1 = time.monotonic()
    done.set()
    worker.join()
    assert t1 - t0 > 0.1, "the plan was too quick to tell"
    middle = [t for t in ticks if t0 + 0.25 * (t1 - t0) < t < t0 + 0.75 * (t1 - t0)]
    # Without the GIL released the worker would not run at all while plan() runs.
    assert len(middle) > 10


def test_simulate(gap_session, gap_plan):
    report = gap_session.simulate(gap_plan, runs=40, seed=7, threads=2)
    assert (report.runs, report.requested_runs, report.seed, report.stop) == (40, 40, 7, "none")
    flight = report.plan
    assert len(flight.nodes) == len(gap_plan.nodes)
    assert flight.nees_joint.shape == (len(gap_plan.nodes),)
    assert 0 <= flight.collisions <= 40 and flight.collision_rate == flight.collisions / 40
    np.testing.assert_array_equal(flight.nodes[-1].P, gap_plan.nodes[-1].P)
    assert flight.nodes[-1].sample_cov_e.shape == (6, 6)
    assert report.baseline is not None
    # The same runs for any thread count, and the same bytes.
    assert gap_session.simulate(gap_plan, runs=40, seed=7, threads=1).to_json() == report.to_json()
    assert json.loads(report.to_json())["runs"] == 40


@needs_cli
def test_simulation_is_the_clis(gap_plan, tmp_path):
    plan_file = tmp_path / "gap.json"
    corridor.write_plan(gap_plan, str(plan_file))
    subprocess.run([CLI, "simulate", str(plan_file), "--scenario", GAP, "--runs", "30",
                    "--seed", "3", "-o", str(tmp_path / "sim")], check=True,
                   stdout=subprocess.DEVNULL)
    report = corridor.simulate(corridor.load_scenario(GAP), gap_plan, runs=30, seed=3)
    assert report.to_json() == (tmp_path / "sim.json").read_text()


def test_simulation_of_another_scenarios_plan_is_refused(gap_plan):
    with pytest.raises(corridor.InputError,
                       match="^simulate: the plan was planned for scenario 'gap', but the "
                             "scenario is 'small-block'$"):
        corridor.simulate(corridor.Scenario(**SMALL), gap_plan, runs=10)


def test_budget_reason_is_an_enum_not_a_message(gap_session):
    stopped = gap_session.plan(modes="TEST4", max_expansions=2)
    assert stopped.status == "budget_exceeded" and stopped.reason == "expansion_limit"
    assert stopped.message.startswith("expansion limit of 2 reached after 2 expansions; ")
