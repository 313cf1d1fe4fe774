"""Plots of the map, the route, the objects and a planned trajectory coloured by speed."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from planner.lanemap import LaneMap, load_map
from planner.planner import PlanResult
from planner.scenario import Scenario, box_corners

if TYPE_CHECKING:
    from matplotlib.axes import Axes


def draw_map(ax: Axes, lane_map: LaneMap) -> None:
    """Lanes as grey strips of their width, junctions filled, centre lines dashed."""
    for lane in lane_map.lanes.values():
        xy = lane.shape
        ax.plot(
            xy[:, 0],
            xy[:, 1],
            color="0.80",
            linewidth=1.0,
            solid_capstyle="butt",
            zorder=0,
        )
        if not lane.is_internal:
            ax.plot(xy[:, 0], xy[:, 1], color="0.55", linewidth=0.6, linestyle="--", zorder=1)
    for junction in lane_map.junctions.values():
        if junction.shape.shape[0] >= 3:
            ax.fill(junction.shape[:, 0], junction.shape[:, 1], color="0.88", zorder=0)


def _strip_lanes(ax: Axes, lane_map: LaneMap) -> None:
    """Road surface: each lane's centre line drawn with its width in data units."""
    from shapely.geometry import LineString

    for lane in lane_map.lanes.values():
        if lane.shape.shape[0] < 2:
            continue
        poly = LineString(lane.shape).buffer(lane.width / 2.0, cap_style="flat")
        if poly.is_empty:
            continue
        for geom in getattr(poly, "geoms", [poly]):
            x, y = geom.exterior.xy
            ax.fill(x, y, color="0.88", linewidth=0, zorder=0)


def draw_box(
    ax: Axes, x: float, y: float, heading: float, length: float, width: float, **style: Any
) -> None:
    """An oriented box."""
    corners = box_corners(x, y, heading, length, width)
    ax.fill(corners[:, 0], corners[:, 1], **style)


def draw_scene(ax: Axes, scenario: Scenario) -> None:
    """The objects (red boxes, their predicted points, their ids) and the ego (green box)."""
    objs = scenario.objects
    for i, oid in enumerate(objs.ids):
        draw_box(
            ax,
            objs.x[i],
            objs.y[i],
            objs.heading[i],
            objs.length[i],
            objs.width[i],
            color="tab:red",
            alpha=0.8,
            zorder=3,
        )
        pts = objs.traj[i][objs.valid[i]]
        if pts.size:
            ax.plot(pts[:, 0], pts[:, 1], ".", color="tab:red", markersize=3, zorder=3)
        ax.annotate(
            oid,
            (objs.x[i], objs.y[i]),
            fontsize=8,
            zorder=4,
            xytext=(4, 4),
            textcoords="offset points",
        )
    ego = scenario.ego
    draw_box(ax, ego.x, ego.y, ego.heading, ego.length, ego.width, color="tab:green", zorder=3)


def plot_plan(
    scenario: Scenario,
    result: PlanResult,
    out: str | Path,
    title: str | None = None,
    view_radius: float = 60.0,
) -> None:
    """Draws map, route, objects (with predicted paths) and the plan coloured by speed.

    Args:
        scenario: The planned scenario.
        result: Its plan.
        out: PNG path.
        title: Figure title (defaults to the status).
        view_radius: Half-size of the view around the ego and its plan [m].
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lane_map = load_map(scenario.map)
    fig, ax = plt.subplots(figsize=(7.0, 7.0))
    _strip_lanes(ax, lane_map)
    draw_map(ax, lane_map)
    path = result.path
    ax.plot(path.x, path.y, color="tab:blue", linewidth=0.8, alpha=0.5, label="route")
    draw_scene(ax, scenario)
    ego = scenario.ego
    tr = result.trajectory
    sc = ax.scatter(
        tr.x,
        tr.y,
        c=tr.speed,
        cmap="viridis",
        s=10,
        zorder=4,
        vmin=0.0,
        vmax=max(14.0, float(np.max(tr.speed))),
    )
    fig.colorbar(sc, ax=ax, label="planned speed [m/s]", shrink=0.8)
    ax.plot(ego.goal_x, ego.goal_y, marker="*", color="k", markersize=10, zorder=4)
    cx = 0.5 * (ego.x + float(tr.x[-1]))
    cy = 0.5 * (ego.y + float(tr.y[-1]))
    ax.set_xlim(cx - view_radius, cx + view_radius)
    ax.set_ylim(cy - view_radius, cy + view_radius)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(
        title
        or f"plan: {result.status.value}"
        + (f" (relaxed: {', '.join(result.relaxed)})" if result.relaxed else "")
    )
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
