"""Shared fixtures: the built-in map, a small generated two-lane crossing, and CARLA's real
Town01 as committed in maps/town01 with a small dataset at the paper's junction (generated
into a temporary folder)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pyarrow as pa
import pytest
from hypothesis import settings

from carla_support import CARLA_TOWN01_NET, CARLA_TOWN01_XODR, PAPER_JUNCTION_ID
from planner.lanemap import LaneMap, load_map

# CI runs the same hypothesis examples every time (no flaky red builds); locally each run
# explores new ones.
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture(scope="session")
def town01() -> LaneMap:
    """The built-in T-junction map, maps/town01_t."""
    return load_map("town01_t")


@pytest.fixture(scope="session")
def crossing(tmp_path_factory: pytest.TempPathFactory) -> LaneMap:
    """A traffic-light crossing at (0, 0) with 200 m arms W, E, N, S and two 3.2 m lanes per
    direction, built with netconvert (eastbound lane centres at y = -4.8 and -1.6)."""
    netconvert = shutil.which("netconvert", path=str(Path(sys.executable).parent))
    netconvert = netconvert or shutil.which("netconvert")
    if netconvert is None:
        pytest.skip("netconvert is not installed")
    folder = tmp_path_factory.mktemp("crossing")
    nodes = [("C", 0, 0, "traffic_light"), ("W", -200, 0, "dead_end"), ("E", 200, 0, "dead_end")]
    nodes += [("N", 0, 200, "dead_end"), ("S", 0, -200, "dead_end")]
    (folder / "x.nod.xml").write_text(
        "<nodes>"
        + "".join(f'<node id="{n}" x="{x}" y="{y}" type="{t}"/>' for n, x, y, t in nodes)
        + "</nodes>"
    )
    arms = [f"{a}{b}" for arm in "WENS" for a, b in ((arm, "C"), ("C", arm))]
    (folder / "x.edg.xml").write_text(
        "<edges>"
        + "".join(
            f'<edge id="{e}" from="{e[0]}" to="{e[1]}" numLanes="2" speed="13.89"/>' for e in arms
        )
        + "</edges>"
    )
    args = ["--node-files", "x.nod.xml", "--edge-files", "x.edg.xml", "-o", "x.net.xml"]
    args += ["--no-turnarounds", "true", "--offset.disable-normalization", "true"]
    subprocess.run([netconvert, *args], cwd=folder, check=True, capture_output=True)
    return load_map(folder / "x.net.xml")


@pytest.fixture(scope="session")
def carla_town01_xodr() -> Path:
    """CARLA's Town01 OpenDRIVE file, maps/town01/Town01.xodr."""
    return CARLA_TOWN01_XODR


@pytest.fixture(scope="session")
def carla_town01() -> Path:
    """Town01's committed netconvert import, maps/town01/town01.net.xml (the map "town01")."""
    return CARLA_TOWN01_NET


@pytest.fixture(scope="session")
def carla_map(carla_town01: Path) -> LaneMap:
    """The imported Town01 as a LaneMap."""
    return load_map(carla_town01)


@pytest.fixture(scope="session")
def carla_town01_dataset(carla_town01: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """40 scenarios generated on Town01 at the paper's junction (two runs, one worker, through
    the command line with the map folder as --map)."""
    from counterfactual.generate import main

    out = tmp_path_factory.mktemp("carla-dataset") / "town01-278"
    args = ["--map", str(carla_town01.parent), "--junction", PAPER_JUNCTION_ID]
    args += ["--scenarios", "40"]
    args += ["--seed", "1", "--scenarios-per-run", "20", "--workers", "1", "--out", str(out)]
    assert main([*args, "--no-progress"]) == 0
    return out


@pytest.fixture(scope="session")
def carla_rows(carla_town01_dataset: Path) -> pa.Table:
    """The rows of carla_town01_dataset."""
    from counterfactual.shards import read_dataset

    return read_dataset(carla_town01_dataset)
