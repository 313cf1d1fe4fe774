"""The shape the code keeps (issue #19): no function in src/ takes more than 8 parameters
(group them in frozen dataclasses); `self` and `cls` do not count."""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
MAX_PARAMETERS = 8


def parameters(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    args = node.args
    names = [a.arg for a in (*args.posonlyargs, *args.args)]
    count = len(names) + len(args.kwonlyargs) + bool(args.vararg) + bool(args.kwarg)
    return count - (1 if names and names[0] in ("self", "cls") else 0)


def test_no_function_takes_more_than_8_parameters() -> None:
    too_many = []
    for path in sorted(SRC.rglob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                if parameters(node) > MAX_PARAMETERS:
                    too_many.append(f"{path.relative_to(SRC)}:{node.lineno} {node.name}")
    assert not too_many, too_many


def test_the_count_sees_every_kind_of_parameter() -> None:
    source = "def f(a, /, b, *c, d, **e): pass\nclass K:\n    def m(self, a): pass\n"
    found = {
        n.name: parameters(n) for n in ast.walk(ast.parse(source)) if isinstance(n, ast.FunctionDef)
    }
    assert found == {"f": 5, "m": 1}
