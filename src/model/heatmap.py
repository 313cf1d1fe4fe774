"""Relevance heatmaps: the largest predicted relevance of a hypothetical object in each road
cell, for one ego state (the paper's Fig. 5 and 6).

    python -m model.heatmap SCENARIO.json --model MODEL_DIR --out heatmap.png
        [--grid out.npz] [--cell 2.0] [--extent 80] [--junction ID]

The ego state (position, heading, speed, goal) comes from the scenario; its objects are
ignored. The grid covers the square of half-size --extent [m] around the junction the ego
approaches (or the junction --junction names; the paper's features are centred on it too), in
cells of --cell metres. A cell is on the road when its centre lies in a lane
(the lane's centre line widened to its width). In each road cell, for every lane through it
(its direction), every movement possible from that lane (the lane sequences its successors
lead to) and every speed of HeatmapConfig.speeds (capped at the lane's limit), one
hypothetical car starts at the cell centre with the lane's heading and drives the movement at
constant speed, keeping its offset from the lane centre. Cars that would start on or right
beside the ego (within HeatmapConfig.ego_clearance lengthwise, as no ego of the dataset does)
are left out. The cell's value is the maximum of the model's predictions over the others; NaN
off the road and under the ego.

The PNG draws the road, the ego and its goal, and the cells on a colour scale in metres. The
grid file holds x_edges (NX+1,), y_edges (NY+1,) and relevance (NX, NY) for the cell
[x_edges[i], x_edges[i+1]) x [y_edges[j], y_edges[j+1]). Prints one JSON line (files, cell and
hypothetical counts, the maximum, build times; the files as written: matplotlib adds .png to a
--out without a suffix, numpy .npz to a --grid without it). Invalid input (a grid of more than
4 million cells, --out an existing directory or a suffix matplotlib cannot write, a folder
that cannot be written: checked before any work): `error: ...` on stderr, nothing on
stdout, exit 2.

Speed: the hypothetical objects of a map window are built once (vectorised along the lanes'
shapes) and kept by :class:`HeatmapBuilder`; their features are kept per ego pose, so that a
repeated heatmap of the same ego costs one batch prediction.
"""

from __future__ import annotations

import json
import math
import sys
import time
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from counterfactual.arguments import OneLineParser
from counterfactual.files import PathError, check_output_file, one_line
from counterfactual.sampling import within_clearance
from model.config import HeatmapConfig
from model.features import ObjectArrays, ObjectRows, select_junction
from model.inference import RelevanceModel
from planner.lanemap import Lane, LaneMap, load_map
from planner.scenario import EgoState

_FEATURE_CACHE_SIZE = 16
# Cells of a heatmap's window: 2,000 x 2,000 (e.g. 4 km square at 2 m); the window's centres,
# road mask and values take ~100 MB, and a finer or wider grid is refused before any work.
MAX_GRID_CELLS = 4_000_000
_KMH = 1.0 / 3.6  # [m/s] per km/h

# The ego states of the paper's Fig. 5 (from the top going straight at 50 and 20 km/h) and
# Fig. 6 (from the left turning right, from the bottom turning left, 50 km/h), 30 m before the
# junction centre of the built-in map.
PAPER_FIGURES: dict[str, EgoState] = {
    "fig5_top_straight_50kmh": EgoState(-2.0, 30.0, -math.pi / 2, 50 * _KMH, -2.0, -200.0),
    "fig5_top_straight_20kmh": EgoState(-2.0, 30.0, -math.pi / 2, 20 * _KMH, -2.0, -200.0),
    "fig6_left_turning_right_50kmh": EgoState(-30.0, -2.0, 0.0, 50 * _KMH, -2.0, -200.0),
    "fig6_bottom_turning_left_50kmh": EgoState(2.0, -30.0, math.pi / 2, 50 * _KMH, -200.0, 2.0),
}


@dataclass(frozen=True)
class RoadCells:
    """The road cells of a square window, C of them.

    Attributes:
        x_edges: (NX + 1,) cell boundaries in x [m].
        y_edges: (NY + 1,) cell boundaries in y [m].
        i: (C,) x index of each road cell.
        j: (C,) y index.
        centre: (C, 2) cell centres [m].
    """

    x_edges: np.ndarray
    y_edges: np.ndarray
    i: np.ndarray
    j: np.ndarray
    centre: np.ndarray


@dataclass(frozen=True)
class Hypotheticals:
    """H hypothetical objects placed in road cells.

    Attributes:
        cell: (H,) index of each object's cell in RoadCells.
        xy: (H, 2) start position (the cell centre) [m].
        heading: (H,) the lane's direction there [rad].
        speed: (H,) constant speed [m/s].
        traj: (H, K, 2) predicted centres [m] at t = dt, ..., K dt.
    """

    cell: np.ndarray
    xy: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    traj: np.ndarray

    def __len__(self) -> int:
        return len(self.cell)


def _object_arrays(objects: Hypotheticals, config: HeatmapConfig) -> ObjectArrays:
    """A window's hypothetical objects as ObjectRows.for_ego takes them."""
    h = len(objects)
    return ObjectArrays(
        ids=np.arange(h).astype(str).astype(object),
        length=np.full(h, config.length),
        width=np.full(h, config.width),
        xy=objects.xy,
        heading=objects.heading,
        speed=objects.speed,
        traj=objects.traj,
    )


@dataclass(frozen=True)
class HeatmapGrid:
    """A relevance heatmap.

    Attributes:
        x_edges: (NX + 1,) [m].
        y_edges: (NY + 1,) [m].
        relevance: (NX, NY) maximum predicted relevance [m] of the cell
            [x_edges[i], x_edges[i+1]) x [y_edges[j], y_edges[j+1]); NaN off the road and where
            every hypothetical object would start on the ego (HeatmapConfig.ego_clearance).
        hypotheticals: Number of hypothetical objects predicted.
    """

    x_edges: np.ndarray
    y_edges: np.ndarray
    relevance: np.ndarray
    hypotheticals: int

    def value_at(self, x: float, y: float) -> float:
        """The value of the cell holding (x, y) [m] (NaN outside the grid)."""
        i = int(np.searchsorted(self.x_edges, x, side="right")) - 1
        j = int(np.searchsorted(self.y_edges, y, side="right")) - 1
        if not (0 <= i < self.relevance.shape[0] and 0 <= j < self.relevance.shape[1]):
            return float("nan")
        return float(self.relevance[i, j])

    def save(self, path: str | Path) -> None:
        """Writes x_edges, y_edges and relevance to an .npz file."""
        np.savez(path, x_edges=self.x_edges, y_edges=self.y_edges, relevance=self.relevance)


def road_cells(lane_map: LaneMap, centre: np.ndarray, cfg: HeatmapConfig) -> RoadCells:
    """The cells of the window around `centre` whose centre lies in a lane."""
    import shapely

    if grid_cells(cfg.half_extent, cfg.cell) > MAX_GRID_CELLS:
        raise ValueError(
            f"a half-extent of {cfg.half_extent:g} m at {cfg.cell:g} m cells makes "
            f"{grid_cells(cfg.half_extent, cfg.cell):,} cells, at most {MAX_GRID_CELLS:,}"
        )
    n = max(1, math.ceil(cfg.half_extent / cfg.cell))
    x_edges = centre[0] + cfg.cell * np.arange(-n, n + 1)
    y_edges = centre[1] + cfg.cell * np.arange(-n, n + 1)
    cx = 0.5 * (x_edges[:-1] + x_edges[1:])
    cy = 0.5 * (y_edges[:-1] + y_edges[1:])
    gx, gy = np.meshgrid(cx, cy, indexing="ij")
    on_road = np.zeros(gx.shape, dtype=bool)
    for polygon in _lane_polygons(lane_map).values():
        on_road |= shapely.contains_xy(polygon, gx, gy)
    i, j = np.nonzero(on_road)
    return RoadCells(x_edges, y_edges, i, j, np.stack([gx[i, j], gy[i, j]], axis=-1))


def _lane_polygons(lane_map: LaneMap) -> dict[str, Any]:
    from shapely.geometry import LineString

    return {
        lane.id: LineString(lane.shape).buffer(lane.width / 2.0, cap_style="flat")
        for lane in lane_map.lanes.values()
        if lane.drivable
    }


def movements(lane_map: LaneMap, lane_id: str, length: float) -> list[np.ndarray]:
    """The centre lines (M, 2) [m] of the movements possible from a lane: each lane sequence
    that its successors lead to, followed until `length` metres beyond the lane's end or a
    dead end."""
    out: list[np.ndarray] = []

    def walk(lane: Lane, points: np.ndarray, beyond: float) -> None:
        nexts = [lane_map.lanes[s] for s in lane.successors if lane_map.lanes[s].drivable]
        if beyond >= length or not nexts:
            out.append(points)
            return
        for nxt in nexts:
            shape = nxt.shape
            if np.allclose(shape[0], points[-1]):
                shape = shape[1:]
            if len(shape):
                walk(nxt, np.concatenate([points, shape]), beyond + nxt.length)
            else:
                walk(nxt, points, beyond)

    start = lane_map.lanes[lane_id]
    walk(start, np.asarray(start.shape, float), 0.0)
    return out


def hypothetical_objects(lane_map: LaneMap, cells: RoadCells, cfg: HeatmapConfig) -> Hypotheticals:
    """The hypothetical objects of every road cell (module doc), vectorised per (lane,
    movement) along the movement's centre line."""
    import shapely

    steps = np.arange(1, cfg.horizon_steps + 1) * cfg.dt
    parts: list[tuple[np.ndarray, ...]] = []
    for lane_id, polygon in _lane_polygons(lane_map).items():
        inside = np.flatnonzero(
            shapely.contains_xy(polygon, cells.centre[:, 0], cells.centre[:, 1])
        )
        if not inside.size:
            continue
        lane = lane_map.lanes[lane_id]
        p = cells.centre[inside]
        s_lane, d_lane, heading = _project(lane.shape, p)
        speeds = np.unique(np.minimum(np.asarray(cfg.speeds, float), lane.speed_limit))
        for line in movements(lane_map, lane_id, cfg.route_length):
            cum = _cumulative(line)
            s = s_lane[:, None, None] + speeds[None, :, None] * steps[None, None, :]
            s = np.minimum(s, cum[-1])  # (P, V, K): the object stops at the movement's end
            xy = _along(line, cum, s, np.broadcast_to(d_lane[:, None, None], s.shape))
            count = len(inside) * len(speeds)
            parts.append(
                (
                    np.repeat(inside, len(speeds)),
                    np.repeat(p, len(speeds), axis=0),
                    np.repeat(heading, len(speeds)),
                    np.tile(speeds, len(inside)),
                    xy.reshape(count, cfg.horizon_steps, 2),
                )
            )
    if not parts:
        raise ValueError("no road cells in the heatmap window")
    cell, xy, heading, speed, traj = (np.concatenate(arrays) for arrays in zip(*parts, strict=True))
    return Hypotheticals(cell=cell, xy=xy, heading=heading, speed=speed, traj=traj)


def _cumulative(line: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(line, axis=0).T))])


def _project(line: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(s [m], signed offset d [m] left positive, heading [rad]) of points on a polyline."""
    a = line[:-1]
    v = np.diff(line, axis=0)
    length_sq = np.maximum(np.einsum("ij,ij->i", v, v), 1e-12)
    rel = points[:, None, :] - a[None, :, :]  # (P, S, 2)
    t = np.clip(np.einsum("psk,sk->ps", rel, v) / length_sq, 0.0, 1.0)
    foot = a[None] + t[..., None] * v[None]
    dist = np.hypot(*(points[:, None, :] - foot).transpose(2, 0, 1))
    seg = np.argmin(dist, axis=1)
    idx = np.arange(len(points))
    cum = _cumulative(line)
    s = cum[seg] + t[idx, seg] * np.sqrt(length_sq[seg])
    heading = np.arctan2(v[seg, 1], v[seg, 0])
    r = points - foot[idx, seg]
    d = -r[:, 0] * np.sin(heading) + r[:, 1] * np.cos(heading)
    return s, d, heading


def _along(line: np.ndarray, cum: np.ndarray, s: np.ndarray, d: np.ndarray) -> np.ndarray:
    """(..., 2) points at arc length s [m] and left offset d [m] along a polyline."""
    seg = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(line) - 2)
    seg_len = np.maximum(cum[seg + 1] - cum[seg], 1e-12)
    frac = (s - cum[seg]) / seg_len
    start, end = line[seg], line[seg + 1]
    base = start + frac[..., None] * (end - start)
    direction = (end - start) / seg_len[..., None]
    normal = np.stack([-direction[..., 1], direction[..., 0]], axis=-1)
    return np.asarray(base + d[..., None] * normal)


def _ego_key(map_name: str, ego: EgoState, junction: str | None) -> tuple[Any, ...]:
    return (
        map_name,
        junction,
        ego.x,
        ego.y,
        ego.heading,
        ego.speed,
        ego.goal_x,
        ego.goal_y,
        ego.length,
        ego.width,
    )


class HeatmapBuilder:
    """Builds heatmaps with one model, keeping what does not change between them.

    Caches (explicit, per builder): the road cells and hypothetical objects per (map, junction
    window), and the hypotheticals' feature matrix per ego pose (the last 16 poses). A warm
    heatmap (same ego) costs one batch prediction and a maximum per cell.

    Every method takes an optional `junction`: the id of the junction the window and the
    features are centred on; None: the one the ego approaches (the first on its route).
    """

    def __init__(self, model: RelevanceModel, config: HeatmapConfig | None = None) -> None:
        self.model = model
        self.config = config or HeatmapConfig()
        self._templates: dict[
            tuple[Any, ...], tuple[RoadCells, Hypotheticals, str, np.ndarray]
        ] = {}
        self._features: OrderedDict[tuple[Any, ...], np.ndarray] = OrderedDict()
        self._arrays: dict[tuple[Any, ...], ObjectArrays] = {}

    def template(
        self, map_name: str, ego: EgoState, junction: str | None = None
    ) -> tuple[RoadCells, Hypotheticals, str, np.ndarray]:
        """(cells, hypothetical objects, junction id, junction centre) of the ego's window.

        Raises:
            model.features.FeatureError: `junction` is not a junction of the map.
        """
        return self._window(map_name, ego, junction)[1]

    def _window(
        self, map_name: str, ego: EgoState, junction: str | None
    ) -> tuple[tuple[Any, ...], tuple[RoadCells, Hypotheticals, str, np.ndarray]]:
        """template's key and template, made on first use with the window's objects as the
        features take them (they do not depend on the ego)."""
        lane_map = load_map(map_name)
        junction_id, centre = select_junction(lane_map, ego, junction)
        key = (str(lane_map.path), junction_id, self.config)
        if key not in self._templates:
            cells = road_cells(lane_map, centre, self.config)
            objects = hypothetical_objects(lane_map, cells, self.config)
            self._templates[key] = (cells, objects, junction_id, centre)
            self._arrays[key] = _object_arrays(objects, self.config)
        return key, self._templates[key]

    def features(self, map_name: str, ego: EgoState, junction: str | None = None) -> np.ndarray:
        """(H, F) features of the window's hypothetical objects around this ego."""
        key = _ego_key(map_name, ego, junction)
        if key in self._features:
            self._features.move_to_end(key)
            return self._features[key]
        window, (_, _, junction_id, centre) = self._window(map_name, ego, junction)
        rows = ObjectRows.for_ego(map_name, ego, (junction_id, centre), self._arrays[window])
        features = self.model.features_of(rows)
        self._features[key] = features
        while len(self._features) > _FEATURE_CACHE_SIZE:
            self._features.popitem(last=False)
        return features

    def grid(self, map_name: str, ego: EgoState, junction: str | None = None) -> HeatmapGrid:
        """The heatmap of one ego state (module doc)."""
        cells, objects, _, _ = self.template(map_name, ego, junction)
        predicted = self.model.predict_features(self.features(map_name, ego, junction))
        cfg = self.config
        ego_box = (ego.x, ego.y, ego.heading, ego.length, ego.width)
        beside = within_clearance(
            ego_box, objects.xy[:, 0], objects.xy[:, 1], cfg.length, cfg.width, cfg.ego_clearance
        )
        best = np.full(len(cells.centre), -np.inf)
        np.maximum.at(best, objects.cell[~beside], predicted[~beside])
        relevance = np.full((len(cells.x_edges) - 1, len(cells.y_edges) - 1), np.nan)
        relevance[cells.i, cells.j] = np.where(np.isfinite(best), best, np.nan)
        return HeatmapGrid(cells.x_edges, cells.y_edges, relevance, len(objects))


def plot_heatmap(
    grid: HeatmapGrid,
    map_name: str,
    ego: EgoState,
    out: str | Path,
    title: str | None = None,
    vmax: float | None = None,
) -> None:
    """Draws the road, the cells on a colour scale [m], the ego (green) and its goal."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon

    from planner.scenario import box_corners

    lane_map = load_map(map_name)
    fig, ax = plt.subplots(figsize=(6.0, 5.2))
    for polygon in _lane_polygons(lane_map).values():
        for geom in getattr(polygon, "geoms", [polygon]):
            x, y = geom.exterior.xy
            ax.fill(x, y, color="0.85", linewidth=0, zorder=0)
    masked = np.ma.masked_invalid(grid.relevance.T)
    top = vmax if vmax is not None else max(1.0, float(np.nanmax(grid.relevance)))
    mesh = ax.pcolormesh(
        grid.x_edges, grid.y_edges, masked, cmap="inferno_r", vmin=0.0, vmax=top, zorder=1
    )
    fig.colorbar(mesh, ax=ax, label="max predicted relevance [m]", shrink=0.85)
    corners = box_corners(ego.x, ego.y, ego.heading, ego.length, ego.width)
    ax.add_patch(Polygon(corners, closed=True, color="tab:green", zorder=3))
    ax.annotate(
        "",
        xy=(ego.x + 6 * math.cos(ego.heading), ego.y + 6 * math.sin(ego.heading)),
        xytext=(ego.x, ego.y),
        arrowprops={"arrowstyle": "->", "color": "tab:green", "lw": 1.5},
        zorder=3,
    )
    gx = float(np.clip(ego.goal_x, grid.x_edges[0], grid.x_edges[-1]))
    gy = float(np.clip(ego.goal_y, grid.y_edges[0], grid.y_edges[-1]))
    ax.plot(gx, gy, marker="*", color="tab:blue", markersize=12, zorder=4, label="goal (direction)")
    ax.set_xlim(grid.x_edges[0], grid.x_edges[-1])
    ax.set_ylim(grid.y_edges[0], grid.y_edges[-1])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(title or f"relevance heatmap, ego at {ego.speed * 3.6:.0f} km/h", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def draw_paper_figures(
    builder: HeatmapBuilder,
    folder: str | Path,
    map_name: str = "town01_t",
    junction: str | None = None,
) -> dict[str, dict[str, float]]:
    """Heatmaps of the paper's Fig. 5 and 6 ego states at the junction
    (model.paper_scenes.figure_egos: PAPER_FIGURES on the built-in map): NAME.png, NAME.npz
    and the ego as a scenario NAME.json in `folder`; the heatmaps of one figure share a colour
    scale.

    Returns:
        {name: {"max_m", "cold_ms", "warm_ms"}}.
    """
    from model.paper_scenes import figure_egos

    egos = figure_egos(map_name, junction)
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    grids: dict[str, HeatmapGrid] = {}
    report: dict[str, dict[str, float]] = {}
    for name, ego in egos.items():
        t0 = time.perf_counter()
        grids[name] = builder.grid(map_name, ego, junction)
        t1 = time.perf_counter()
        builder.grid(map_name, ego, junction)
        t2 = time.perf_counter()
        report[name] = {
            "max_m": float(np.nanmax(grids[name].relevance)),
            "cold_ms": (t1 - t0) * 1e3,
            "warm_ms": (t2 - t1) * 1e3,
        }
    for name, grid in grids.items():
        ego = egos[name]
        figure = name.split("_")[0]  # one colour scale per figure of the paper
        top = max(1.0, *(r["max_m"] for n, r in report.items() if n.startswith(figure)))
        title = name.replace("_", " ")
        plot_heatmap(grid, map_name, ego, out / f"{name}.png", title=title, vmax=top)
        grid.save(out / f"{name}.npz")
        goal = {"x": ego.goal_x, "y": ego.goal_y}
        state = {"x": ego.x, "y": ego.y, "heading": ego.heading, "speed": ego.speed, "goal": goal}
        (out / f"{name}.json").write_text(json.dumps({"map": map_name, "ego": state}) + "\n")
    return report


def grid_cells(half_extent: float, cell: float) -> int:
    """Cells of the square window of half-size `half_extent` [m] in cells of `cell` [m]."""
    return (2 * max(1, math.ceil(half_extent / cell))) ** 2


def figure_path(out: str | Path) -> Path:
    """The file a figure is written to (matplotlib adds '.png' to a name without a suffix),
    checked before any work.

    Raises:
        ValueError: a suffix matplotlib cannot write.
        counterfactual.files.PathError: a directory, or a folder that cannot be written.
    """
    path = Path(out)
    if path.is_dir():
        raise PathError(f"--out {path}: is a directory, expected a file name such as {path}.png")
    if not path.suffix:
        path = path.with_name(path.name + ".png")
    from matplotlib.figure import Figure

    formats = Figure().canvas.get_supported_filetypes()
    if path.suffix.lower().lstrip(".") not in formats:
        raise ValueError(
            f"--out {out}: cannot write {path.suffix} figures (use one of "
            f"{', '.join('.' + f for f in sorted(formats))})"
        )
    return check_output_file(path, "--out")


def npz_path(out: str | Path) -> Path:
    """The file numpy's savez writes for `out` (it adds '.npz' when missing), checked.

    Raises:
        counterfactual.files.PathError: a directory, or a folder that cannot be written.
    """
    path = Path(out)
    if path.is_dir():
        raise PathError(f"--grid {path}: is a directory, expected a file name such as {path}.npz")
    if path.suffix != ".npz":
        path = path.with_name(path.name + ".npz")
    return check_output_file(path, "--grid")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    from model.inference import ModelError
    from planner.cli import DefaultsHelpFormatter, fail, load_scenario
    from planner.route import RouteError

    parser = OneLineParser(
        prog="python -m model.heatmap",
        description="Relevance heatmap of one ego state.",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument("scenario", help="scenario JSON (the ego; its objects are ignored)")
    parser.add_argument("--model", required=True, help="model directory (model.train)")
    parser.add_argument("--out", required=True, help="PNG to write")
    parser.add_argument("--grid", help="also write the grid (.npz)")
    parser.add_argument("--cell", type=float, default=HeatmapConfig.cell, help="cell size [m]")
    parser.add_argument(
        "--extent", type=float, default=HeatmapConfig.half_extent, help="window half-size [m]"
    )
    parser.add_argument(
        "--junction",
        metavar="ID",
        help="junction the grid and the features are centred on (default: the one the ego "
        "approaches)",
    )
    parser.add_argument("--title", help="figure title")
    args = parser.parse_args(argv)
    if not (math.isfinite(args.cell) and args.cell > 0.0):
        fail(f"--cell must be > 0, got {args.cell}")
    if not (math.isfinite(args.extent) and args.extent >= args.cell):
        fail(f"--extent must be >= --cell, got {args.extent}")
    if grid_cells(args.extent, args.cell) > MAX_GRID_CELLS:
        fail(
            f"--extent {args.extent:g} at --cell {args.cell:g} makes "
            f"{grid_cells(args.extent, args.cell):,} cells, at most {MAX_GRID_CELLS:,}"
        )
    try:
        png = figure_path(args.out)
        grid_file = npz_path(args.grid) if args.grid else None
    except (PathError, ValueError) as e:
        fail(one_line(e))
    scenario = load_scenario(args.scenario)
    try:
        model = RelevanceModel.load(args.model)
    except ModelError as e:
        fail(str(e))
    config = replace(HeatmapConfig(), cell=args.cell, half_extent=args.extent)
    builder = HeatmapBuilder(model, config)
    try:
        t0 = time.perf_counter()
        grid = builder.grid(scenario.map, scenario.ego, args.junction)
        t1 = time.perf_counter()
        builder.grid(scenario.map, scenario.ego, args.junction)
        t2 = time.perf_counter()
    except (RouteError, ValueError) as e:
        fail(str(e))
    try:
        png.parent.mkdir(parents=True, exist_ok=True)
        plot_heatmap(grid, scenario.map, scenario.ego, png, title=args.title)
        if grid_file is not None:
            grid_file.parent.mkdir(parents=True, exist_ok=True)
            grid.save(grid_file)
    except OSError as e:
        fail(f"cannot write the heatmap: {e.strerror or one_line(e)}")
    road = np.isfinite(grid.relevance)
    out = {
        "png": str(png),
        "grid": None if grid_file is None else str(grid_file),
        "road_cells": int(road.sum()),
        "hypotheticals": grid.hypotheticals,
        "max_relevance_m": float(np.nanmax(grid.relevance)) if road.any() else 0.0,
        "cold_ms": (t1 - t0) * 1e3,
        "warm_ms": (t2 - t1) * 1e3,
        "compiled": model.compiled,
    }
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
