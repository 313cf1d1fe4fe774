"""Map tools.

    python -m planner.maps import-opendrive MAP.xodr --out maps/NAME/

imports an OpenDRIVE map (e.g. CARLA's Town01) into maps/NAME/NAME.net.xml with netconvert:
traffic-light programs discarded (the paper's junctions have none), no U-turns, driving lanes
only (netconvert skips sidewalks and shoulders unless asked), detailed internal junction lanes.
Coordinates are netconvert's default: the OpenDRIVE coordinates plus the net offset it reports
(for CARLA's Town01, (0.06, 328.61): the frame the relevance paper's authors used).

netconvert heads its output with a comment holding the time and the input and output paths;
the import replaces it with one that names the input file, its SHA-256, the netconvert version
and the options. So importing the same file again, into any folder, writes the same bytes, and
a dataset generated on the first import resumes on the second (the manifest keeps the map's
SHA-256).
"""

from __future__ import annotations

import argparse
import hashlib
import re
import shutil
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

from planner.cli import DefaultsHelpFormatter, fail
from planner.lanemap import MapError, load_map


def netconvert_binary() -> str:
    """The netconvert of this environment (the eclipse-sumo package's, next to python)."""
    here = Path(sys.executable).parent / "netconvert"
    if here.exists():
        return str(here)
    found = shutil.which("netconvert")
    if found is None:
        raise MapError("netconvert not found (install the eclipse-sumo package)")
    return found


def import_opendrive(xodr: Path, out_dir: Path) -> Path:
    """Converts an OpenDRIVE file to out_dir/<out_dir name>.net.xml; returns its path.

    Raises:
        MapError: the input is missing or netconvert fails (its last message says why).
    """
    if not xodr.is_file():
        raise MapError(f"no such OpenDRIVE file: {xodr}")
    out_dir.mkdir(parents=True, exist_ok=True)
    net = out_dir / f"{out_dir.resolve().name}.net.xml"
    options = {
        "tls.discard-loaded": "true",
        "no-turnarounds": "true",
        "junctions.internal-link-detail": "20",
        "no-warnings": "true",
    }
    command = [netconvert_binary(), "--opendrive-files", str(xodr), "--output-file", str(net)]
    command += [arg for name, value in options.items() for arg in (f"--{name}", value)]
    proc = subprocess.run(command, capture_output=True, text=True, check=False)
    if proc.returncode != 0 or not net.is_file():
        lines = (proc.stderr or proc.stdout).strip().splitlines()
        raise MapError(f"netconvert failed on {xodr}: {lines[-1] if lines else proc.returncode}")
    # As name=value: "--" would end the XML comment.
    named = ", ".join(f"{name}={value}" for name, value in options.items())
    net.write_text(stable_header(net.read_text(encoding="utf-8"), xodr, named), encoding="utf-8")
    load_map(net)  # it must load as a lane graph
    return net


def stable_header(text: str, xodr: Path, options: str) -> str:
    """netconvert's output with its first comment (time, paths) replaced by the input's name
    and SHA-256, the netconvert version and the options (module docstring)."""
    start = text.find("<!--")
    end = text.find("-->", start)
    if start < 0 or end < 0:
        return text
    version = re.search(r"netconvert ([\w.+-]+)", text[start:end])
    digest = hashlib.sha256(xodr.read_bytes()).hexdigest()
    comment = (
        f"<!-- {xodr.name} (SHA-256 {digest}) imported by planner.maps with Eclipse SUMO"
        f" netconvert {version.group(1) if version else '(unknown version)'}: {options} -->"
    )
    return text[:start] + comment + text[end + len("-->") :]


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    parser = argparse.ArgumentParser(
        prog="python -m planner.maps", description=__doc__, formatter_class=DefaultsHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", required=True)
    imp = sub.add_parser(
        "import-opendrive",
        help="import an OpenDRIVE map with netconvert",
        formatter_class=DefaultsHelpFormatter,
    )
    imp.add_argument("xodr", type=Path, help="the .xodr file")
    imp.add_argument("--out", required=True, type=Path, help="the map folder to write")
    args = parser.parse_args(argv)
    try:
        net = import_opendrive(args.xodr, args.out)
    except MapError as e:
        fail(str(e))
    lane_map = load_map(net)
    junctions = [j for j in lane_map.junctions.values() if j.type not in ("dead_end", "internal")]
    print(f"wrote {net}: {len(lane_map.lanes)} lanes, {len(junctions)} junctions")
    return 0


if __name__ == "__main__":
    sys.exit(main())
