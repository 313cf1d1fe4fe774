"""Test support: where CARLA's Town01 lies beside the repository (../shared/maps, not part of
it) and the paper's junction on it."""

from __future__ import annotations

from pathlib import Path

CARLA_TOWN01_XODR = (
    Path(__file__).resolve().parents[2] / "shared" / "maps" / "carla-town01" / "Town01.xodr"
)
# The paper's junction on Town01, in the authors' SUMO coordinates [m] (the folder's README):
# junction '278' of a netconvert import, centre (331.3, 196.5).
PAPER_JUNCTION_XY = (336.7, 197.0)
PAPER_JUNCTION_ID = "278"
