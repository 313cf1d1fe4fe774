"""model.pipeline's dataset step (shared by `make demo` and `make reproduce`): its own folder
is resumed under the same code and generated anew under other code; another configuration is
still refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from counterfactual import DatasetError
from counterfactual.dataset import labeller_code_sha256
from counterfactual.shards import read_dataset
from model.pipeline import generate_step


def test_a_dataset_labelled_by_other_code_is_generated_anew(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "dataset"
    first = generate_step(out, "town01_t", 10, 5, 1)
    rows = read_dataset(out)
    # The same code resumes: nothing is generated again.
    assert generate_step(out, "town01_t", 10, 5, 1)["last_invocation"]["units_run"] == 0
    manifest = out / "_manifest.json"
    recorded = json.loads(manifest.read_text())
    manifest.write_text(json.dumps({**recorded, "code_sha256": "0" * 64}))
    # A file that is not the dataset's: nothing is deleted.
    (out / "notes.txt").write_text("mine")
    with pytest.raises(DatasetError, match=r"not the dataset's \(notes\.txt\): not deleted"):
        generate_step(out, "town01_t", 10, 5, 1)
    assert read_dataset(out).equals(rows)
    (out / "notes.txt").unlink()
    capsys.readouterr()
    again = generate_step(out, "town01_t", 10, 5, 1)
    assert "labelled by other planner or labeller code; generating it anew" in (
        capsys.readouterr().out
    )
    assert again["code_sha256"] == labeller_code_sha256()
    assert again["last_invocation"]["units_run"] == first["counts"]["units"]
    assert read_dataset(out).equals(rows)
    # Another configuration is not this folder's dataset to delete.
    with pytest.raises(DatasetError, match="seed differs"):
        generate_step(out, "town01_t", 10, 6, 1)
    assert read_dataset(out).equals(rows)
