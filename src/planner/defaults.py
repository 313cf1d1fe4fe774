"""`python -m planner.defaults > planner.toml`: the default planner configuration as TOML, a
file to start from for `--config` (every key is optional; unknown keys are rejected)."""

from __future__ import annotations

import sys

from planner.config import PlannerConfig


def main() -> int:
    """Prints the defaults."""
    sys.stdout.write(PlannerConfig().to_toml())
    return 0


if __name__ == "__main__":
    sys.exit(main())
