"""Import rules: one module talks to SUMO's simulation; Ray is optional."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "src"


def test_only_traffic_imports_libsumo_or_traci() -> None:
    importers = []
    for path in sorted(SRC.rglob("*.py")):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            if any(n.split(".")[0] in {"libsumo", "traci"} for n in names):
                importers.append(path.relative_to(SRC).as_posix())
    assert sorted(set(importers)) == ["counterfactual/traffic.py"]


def test_labelling_and_the_dataset_api_need_neither_sumo_nor_ray() -> None:
    code = (
        "import sys, counterfactual, counterfactual.dataset, counterfactual.generate, "
        "counterfactual.compare, counterfactual.relevance; "
        "print(sorted(m for m in ('ray', 'libsumo', 'traci') if m in sys.modules))"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == "[]"
