"""`python -m model.demo`: a map or junction that cannot be used is refused before any work."""

from __future__ import annotations

from pathlib import Path

import pytest

from model.demo import main


@pytest.mark.parametrize(
    ("args", "message"),
    [(["--map", "nowhere"], "unknown map"), (["--map", "town01", "--junction", "999"], "999")],
)
def test_a_bad_map_or_junction_exits_2(
    args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        main([*args, "--out", str(tmp_path / "demo")])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and message in err and err.count("\n") == 1
    assert not (tmp_path / "demo").exists()
