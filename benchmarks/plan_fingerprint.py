"""Plans and labels as numbers, to show that a change of the planner's code keeps them.

    python benchmarks/plan_fingerprint.py save OUT.npz [--data DATASET_DIR]
    python benchmarks/plan_fingerprint.py compare OLD.npz NEW.npz [--tolerance 1e-9]

`save` plans the 16 examples and the 25 dense benchmark scenes (seeds 0-24) and writes each
plan's trajectory (x, y, heading, speed), status and decisions; with --data, also every label
of a generated dataset (`python -m counterfactual.generate ...`), keyed by scenario and object.
`compare` prints the largest difference and every decision, status or label that differs, and
exits 1 when anything differs by more than the tolerance [m, m/s, rad]. The files are large:
keep them out of git.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))


def _plans() -> dict[str, np.ndarray]:
    from dense_scene import dense_scene
    from planner import Scenario, plan

    scenes = {p.stem: Scenario.load(p) for p in sorted((ROOT / "examples").glob("*.json"))}
    scenes.update({f"dense{seed}": dense_scene(20, seed) for seed in range(25)})
    out: dict[str, np.ndarray] = {}
    for name, scene in scenes.items():
        result = plan(scene)
        tr = result.trajectory
        out[f"plan/{name}"] = np.stack([tr.x, tr.y, tr.heading, tr.speed])
        decisions = {d.object_id: d.decision.value for d in result.decisions}
        meta = {"status": str(result.status), "decisions": decisions}
        meta["collisions"] = sorted(str(c) for c in result.collisions)
        out[f"meta/{name}"] = np.array(json.dumps(meta, sort_keys=True))
    return out


def _labels(data: pathlib.Path) -> dict[str, np.ndarray]:
    import pyarrow.dataset as ds

    table = ds.dataset(sorted(str(p) for p in data.rglob("*.parquet")), format="parquet")
    cols = table.to_table(
        columns=["scenario_id", "object_id", "relevance", "relevance_remove"]
    ).to_pydict()
    pairs = zip(cols["scenario_id"], cols["object_id"], strict=True)
    keys = np.array([f"{s}/{o}" for s, o in pairs])
    order = np.argsort(keys)
    return {
        "labels/keys": keys[order],
        "labels/add": np.asarray(cols["relevance"])[order],
        "labels/remove": np.asarray(cols["relevance_remove"])[order],
    }


def save(out: pathlib.Path, data: pathlib.Path | None) -> None:
    arrays = _plans()
    if data is not None:
        arrays.update(_labels(data))
    np.savez_compressed(out, **arrays)
    print(f"{out}: {sum(k.startswith('plan/') for k in arrays)} plans")


def compare(old_path: pathlib.Path, new_path: pathlib.Path, tolerance: float) -> int:
    old, new = np.load(old_path), np.load(new_path)
    bad, worst = 0, 0.0
    for key in sorted(set(old.files) | set(new.files)):
        if key not in old.files or key not in new.files:
            print(f"{key}: only in one file")
            bad += 1
            continue
        a, b = old[key], new[key]
        if key.startswith("meta/") or key == "labels/keys":
            if not np.array_equal(a, b):
                print(f"{key}: differs\n  old {a}\n  new {b}" if a.ndim == 0 else f"{key}: differ")
                bad += 1
            continue
        diff = np.abs(a - b)
        both_inf = (a == b) | (np.isnan(a) & np.isnan(b))
        diff = np.where(both_inf, 0.0, diff)
        worst = max(worst, float(diff.max(initial=0.0)))
        over = np.flatnonzero(diff.reshape(-1) > tolerance)
        if over.size:
            bad += 1
            print(f"{key}: {over.size} values differ, max {diff.max():.3g}")
            if key.startswith("labels/"):
                keys = new["labels/keys"]
                for j in over[:20]:
                    print(f"  {keys[j]}: {a[j]!r} -> {b[j]!r}")
    print(f"largest difference {worst:.3g}; {bad} keys beyond {tolerance:g}")
    return 1 if bad else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    s = sub.add_parser("save", help="plan the scenes (and read the labels) into OUT.npz")
    s.add_argument("out", type=pathlib.Path)
    s.add_argument("--data", type=pathlib.Path, help="a generated dataset folder")
    c = sub.add_parser("compare", help="compare two saved files")
    c.add_argument("old", type=pathlib.Path)
    c.add_argument("new", type=pathlib.Path)
    c.add_argument("--tolerance", type=float, default=1e-9, help="[m, m/s, rad]")
    args = parser.parse_args()
    if args.command == "save":
        save(args.out, args.data)
        return 0
    return compare(args.old, args.new, args.tolerance)


if __name__ == "__main__":
    raise SystemExit(main())
