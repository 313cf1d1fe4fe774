"""Test support: CARLA's Town01 as the project holds it (maps/town01: Town01.xodr, its MIT
licence and the committed netconvert import town01.net.xml) and the paper's junction on it."""

from __future__ import annotations

from pathlib import Path

CARLA_TOWN01_DIR = Path(__file__).resolve().parents[1] / "maps" / "town01"
CARLA_TOWN01_XODR = CARLA_TOWN01_DIR / "Town01.xodr"
CARLA_TOWN01_NET = CARLA_TOWN01_DIR / "town01.net.xml"
# The authors' junction centre, in the frame of our import [m] (the issue #20 and
# ../shared/maps/carla-town01/README.md): junction '278' of the import, centre (331.3, 196.5),
# is the nearest junction.
PAPER_JUNCTION_XY = (336.7, 197.0)
PAPER_JUNCTION_ID = "278"
