"""Input validation: every bound of planner.validation refuses what it should with one line
naming the field and the allowed range, and accepts what it should."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys
import warnings
from pathlib import Path
from typing import Any

import pytest

from counterfactual.relevance import main as relevance_main
from planner import PlannerConfig, Scenario
from planner import validation as bounds
from planner.cli import output_path_problem
from planner.config import (
    ConfigError,
    HorizonConfig,
    LimitsConfig,
    NudgeConfig,
    ObstacleConfig,
    SolverConfig,
    installed_solvers,
)
from planner.lanemap import MapError, load_map
from planner.plan import main as plan_main
from planner.scenario import ScenarioError

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
TOWN01_T = ROOT / "maps" / "town01_t" / "town01_t.net.xml"


def stopped_car() -> dict[str, Any]:
    return json.loads((EXAMPLES / "stopped_car_ahead.json").read_text())


def test_out_of_range_names_the_range_and_refuses_nan_inf_bools_and_huge_integers() -> None:
    speed = bounds.SPEED
    assert bounds.out_of_range(13.89, speed) is None and bounds.out_of_range(0, speed) is None
    assert bounds.out_of_range(70.0, speed) is None
    assert bounds.out_of_range(70.01, speed) == "70.01 is outside [0, 70] m/s"
    assert bounds.out_of_range(math.nan, speed) == "must be finite, in [0, 70] m/s (got nan)"
    assert "finite" in str(bounds.out_of_range(-math.inf, speed))
    assert bounds.out_of_range(True, speed) == "must be a number in [0, 70] m/s"
    assert bounds.out_of_range("3", speed) == "must be a number in [0, 70] m/s"
    assert "1329 bits" in str(bounds.out_of_range(10**400, speed))
    steps = bounds.HORIZON_BOUNDS["steps"]
    assert bounds.out_of_range(50, steps) is None
    assert bounds.out_of_range(50.0, steps) == "must be an integer in [2, 600]"


def test_every_numeric_config_field_has_a_documented_bound() -> None:
    tables = {
        "horizon": bounds.HORIZON_BOUNDS,
        "limits": bounds.LIMITS_BOUNDS,
        "cost": bounds.COST_BOUNDS,
        "obstacles": bounds.OBSTACLE_BOUNDS,
        "nudge": bounds.NUDGE_BOUNDS,
        "solver": bounds.SOLVER_BOUNDS,
        "numerics": bounds.NUMERICS_BOUNDS,
    }
    config = PlannerConfig()
    docs = (ROOT / "docs" / "inputs.md").read_text()
    for top in dataclasses.fields(config):
        section = getattr(config, top.name)
        for f in dataclasses.fields(section):
            value = getattr(section, f.name)
            if isinstance(value, bool | str):
                continue
            bound = tables[top.name].get(f.name)
            assert bound is not None, f"{top.name}.{f.name} has no bound"
            assert bound.low <= value <= bound.high, f"the default of {top.name}.{f.name}"
            assert bound.unit is not None and bound.why
            row = f"| `{top.name}.{f.name}` | {value:g} | {bound.describe()}"
            assert row in docs, f"docs/inputs.md has no row {row}"


@pytest.mark.parametrize(
    ("config", "message"),
    [
        (lambda: HorizonConfig(dt=math.nan), "'horizon.dt': must be finite, in [0.01, 0.1] s"),
        (lambda: HorizonConfig(dt=0.2), "'horizon.dt': 0.2 is outside [0.01, 0.1] s"),
        (lambda: HorizonConfig(steps=10**6), "'horizon.steps': 1e+06 is outside [2, 600]"),
        (lambda: HorizonConfig(path_resolution=1e-4), "'horizon.path_resolution': 0.0001 is"),
        (lambda: HorizonConfig(dt=0.1, steps=400), "steps * dt = 40 s, at most 30 s"),
        (lambda: LimitsConfig(min_accel=-1e-9), "'limits.min_accel': -1e-09 is outside"),
        (lambda: LimitsConfig(hard_min_accel=-0.5), "hard_min_accel <= min_accel"),
        (lambda: LimitsConfig(max_jerk=2.0), "max_jerk <= hard_max_jerk"),
        (lambda: ObstacleConfig(stop_margin=math.nan), "'obstacles.stop_margin': must be finite"),
        (lambda: ObstacleConfig(lateral_margin=-5.0), "'obstacles.lateral_margin': -5 is outside"),
        (lambda: ObstacleConfig(analysis_dt=0.01, analysis_horizon=61.0), "analysis_horizon"),
        (lambda: NudgeConfig(length=0.0), "'nudge.length': 0 is outside [10, 500] m"),
        (lambda: NudgeConfig(resolution=0.0), "'nudge.resolution'"),
        (lambda: NudgeConfig(length=500.0, resolution=0.1), "5001 points, at most 2001"),
        (lambda: SolverConfig(eps_abs=-1.0), "'solver.eps_abs': -1 is outside [1e-10, 0.01]"),
        (lambda: SolverConfig(max_iter=2**63 - 1), "'solver.max_iter'"),
        (lambda: SolverConfig(check_termination=0), "'solver.check_termination'"),
        (lambda: SolverConfig(name="proxqp"), "'solver.name' = 'proxqp' is not an installed"),
    ],
)
def test_a_config_outside_its_bounds_is_refused_in_one_line(config: Any, message: str) -> None:
    section = config()
    name = {
        HorizonConfig: "horizon",
        LimitsConfig: "limits",
        ObstacleConfig: "obstacles",
        NudgeConfig: "nudge",
        SolverConfig: "solver",
    }[type(section)]
    with pytest.raises(ConfigError) as exc:
        PlannerConfig(**{name: section})
    assert message in str(exc.value) and "\n" not in str(exc.value)


def test_steps_times_iterations_is_capped_and_the_ends_of_each_bound_are_accepted() -> None:
    with pytest.raises(ConfigError, match=r"steps \* solver.max_iter = 3000000, at most 2000000"):
        PlannerConfig(horizon=HorizonConfig(dt=0.05, steps=600), solver=SolverConfig(max_iter=5000))
    PlannerConfig(horizon=HorizonConfig(dt=0.05, steps=600), solver=SolverConfig(max_iter=3333))
    PlannerConfig(horizon=HorizonConfig(dt=0.01, steps=2, path_resolution=5.0))
    PlannerConfig(solver=SolverConfig(eps_abs=1e-10, eps_rel=1e-2, max_iter=40_000, rho=1e6))


def test_the_solver_names_are_osqp_and_the_installed_qpsolvers_backends() -> None:
    import qpsolvers

    assert installed_solvers() == tuple(sorted({"osqp", *qpsolvers.available_solvers}))
    for name in installed_solvers():
        assert PlannerConfig(solver=SolverConfig(name=name)).solver.name == name


@pytest.mark.parametrize(
    ("path", "value", "field", "message"),
    [
        (("ego", "speed"), 1e6, "ego.speed", "1e+06 is outside [0, 70] m/s"),
        (("ego", "speed"), 1e300, "ego.speed", "outside [0, 70] m/s"),
        (("ego", "speed"), 10**400, "ego.speed", "an integer of 1329 bits"),
        (("ego", "acceleration"), -11.0, "ego.acceleration", "-11 is outside [-10, 10] m/s^2"),
        (("ego", "goal", "x"), -1e308, "ego.goal.x", "outside [-1e+06, 1e+06] m"),
        (("ego", "length"), 0.0, "ego.length", "0 is outside [0.1, 30] m"),
        (("ego", "width"), 31.0, "ego.width", "31 is outside [0.1, 30] m"),
        (("ego", "heading"), 100.0, "ego.heading", "outside [-6.28319, 6.28319] rad"),
        (("objects", 0, "speed"), 71.0, "objects[0].speed", "71 is outside [0, 70] m/s"),
        (("objects", 0, "length"), 1e-3, "objects[0].length", "is outside [0.1, 30] m"),
        (("objects", 0, "predicted_trajectory", "dt"), 0.0, "predicted_trajectory.dt", "[0.01"),
        (("objects", 0, "predicted_trajectory", "points"), [[1e7, 0.0]], "points[0]", "[-1e+06"),
        (("objects", 0, "id"), "x" * 300, "objects[0].id", "at most 256 characters"),
        (("map",), "m" * 5000, "map", "at most 1024 characters"),
    ],
)
def test_a_scene_outside_its_bounds_is_refused_naming_the_field_and_range(
    path: tuple[Any, ...], value: Any, field: str, message: str
) -> None:
    doc = stopped_car()
    target: Any = doc
    for key in path[:-1]:
        target = target[key]
    target[path[-1]] = value
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning on the way
        with pytest.raises(ScenarioError) as exc:
            Scenario.from_dict(doc)
    assert exc.value.field.endswith(field) and message in str(exc.value)


def test_positions_far_outside_the_map_are_refused_and_near_ones_accepted() -> None:
    _, ymin, xmax, _ = load_map("town01_t").bounds
    doc = stopped_car()
    doc["objects"][0]["x"] = xmax + bounds.MAP_MARGIN + 1.0
    with pytest.raises(ScenarioError, match=r"objects\[0\]: x = .* outside the map's bounds"):
        Scenario.from_dict(doc)
    doc["objects"][0]["x"] = xmax + bounds.MAP_MARGIN - 1.0
    assert len(Scenario.from_dict(doc).objects) == 1
    doc["objects"][0]["predicted_trajectory"]["points"][3] = [0.0, ymin - 2 * bounds.MAP_MARGIN]
    with pytest.raises(ScenarioError, match=r"points\[3\]: y = "):
        Scenario.from_dict(doc)
    assert len(Scenario.from_dict(doc, check_map=False).objects) == 1


def test_too_many_objects_or_points_are_refused() -> None:
    doc = stopped_car()
    obj = doc["objects"][0]
    doc["objects"] = [dict(obj, id=f"o{i}") for i in range(bounds.MAX_OBJECTS + 1)]
    with pytest.raises(ScenarioError, match="objects: 501 objects, at most 500"):
        Scenario.from_dict(doc, check_map=False)
    doc["objects"] = [obj]
    obj["predicted_trajectory"]["points"] = [[-2.0, 20.0]] * (bounds.MAX_POINTS + 1)
    with pytest.raises(ScenarioError, match="points: 1001 points, at most 1000"):
        Scenario.from_dict(doc, check_map=False)


@pytest.mark.parametrize(
    ("raw", "message"),
    [
        (b'{"map": "town01_t\xff"}', "file: not UTF-8 text (byte 17)"),
        (b"[" * 100_000, "json: nested too deeply"),
        (b'{"map": "town01_t", "ego": {"speed": ' + b"1" * 5000 + b"}}", "json: Exceeds the limit"),
        (b'{"map": "town01_t", "ego": ', "json: malformed JSON"),
    ],
)
def test_damaged_files_are_one_scenario_error(tmp_path: Path, raw: bytes, message: str) -> None:
    path = tmp_path / "scene.json"
    path.write_bytes(raw)
    with pytest.raises(ScenarioError) as exc:
        Scenario.load(path)
    assert str(exc.value).startswith(message) and "\n" not in str(exc.value)


def test_a_file_larger_than_the_limit_is_refused_before_it_is_parsed(tmp_path: Path) -> None:
    path = tmp_path / "huge.json"
    with open(path, "wb") as f:
        f.truncate(bounds.MAX_SCENARIO_BYTES + 1)
    with pytest.raises(ScenarioError, match="file: larger than 64 MiB"):
        Scenario.load(path)


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ('speed="13.89"', 'speed="nan"', "speed must be finite, in [0.01, 100] m/s (got nan)"),
        ('speed="13.89"', 'speed="-5"', "speed -5 is outside [0.01, 100] m/s"),
        ('width="4.00"', 'width="-1"', "width -1 is outside [0.01, 100] m"),
        ('shape="-2.00,8.00', 'shape="nan,8.00', "shape must be finite"),
    ],
)
def test_a_map_with_a_damaged_lane_is_a_map_error(
    tmp_path: Path, old: str, new: str, message: str
) -> None:
    """A lane of town01_t damaged: a MapError naming it, and a ScenarioError
    on its map field for a scene on that map."""
    net = tmp_path / "damaged.net.xml"
    net.write_text(TOWN01_T.read_text().replace(old, new, 1))
    with pytest.raises(MapError) as exc:
        load_map(net)
    assert message in str(exc.value) and "lane ':C_" in str(exc.value)
    doc = stopped_car()
    doc["map"] = str(net)
    with pytest.raises(ScenarioError, match="map: lane ':C_"):
        Scenario.from_dict(doc)


def test_output_paths_are_checked(tmp_path: Path) -> None:
    png = frozenset({".png"})
    assert output_path_problem(str(tmp_path / "plan.png"), png) is None
    assert "is a directory" in str(output_path_problem(str(tmp_path), png))
    assert "does not exist" in str(output_path_problem(str(tmp_path / "no" / "p.png"), png))
    assert "must end in one of .png" in str(output_path_problem(str(tmp_path / "p.txt"), png))
    (tmp_path / "plan.png").write_bytes(b"old")
    assert output_path_problem(str(tmp_path / "plan.png"), png) is None  # overwritten


def run(module: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", module, *args], capture_output=True, text=True, check=False
    )


def test_the_plot_path_is_checked_before_the_scene_is_read(tmp_path: Path) -> None:
    """A directory as --plot fails at once, even with a scene that does not exist."""
    proc = run("planner.plan", str(tmp_path / "missing.json"), "--plot", str(tmp_path))
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr == f"error: --plot: cannot write '{tmp_path}' is a directory\n"


def test_usage_errors_and_an_uninstalled_solver_are_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scene = str(EXAMPLES / "free_road.json")
    for main, argv in (
        (plan_main, [scene, "--nonsense"]),
        (plan_main, []),
        (relevance_main, [scene, "--mode", "sideways"]),
    ):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        out, err = capsys.readouterr()
        assert exc.value.code == 2 and out == "" and err.count("\n") == 1, err
        assert err.startswith("error: python -m ")
    toml = tmp_path / "solver.toml"
    toml.write_text('[solver]\nname = "proxqp"\n')
    for main in (plan_main, relevance_main):
        with pytest.raises(SystemExit) as exc:
            main([scene, "--config", str(toml)])
        out, err = capsys.readouterr()
        assert exc.value.code == 2 and out == "" and err.count("\n") == 1
        assert "'proxqp' is not an installed QP solver; installed: " in err and "osqp" in err
