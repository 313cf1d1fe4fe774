"""The dataset folder is one Parquet dataset: common readers load it with no options, and
datasets written before the manifest's rename (manifest.json) are still read and resumed."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pyarrow as pa
import pyarrow.dataset as ds
import pytest
from cf_support import SMALL

from counterfactual import GenerateConfig
from counterfactual.dataset import generate_dataset
from counterfactual.shards import LEGACY_MANIFEST, MANIFEST, manifest_path, read_dataset


@pytest.fixture(scope="module")
def rows(small_dataset: Path) -> pa.Table:
    return read_dataset(small_dataset)


def test_the_manifest_is_hidden_from_parquet_readers(small_dataset: Path) -> None:
    assert MANIFEST.startswith("_")
    assert (small_dataset / MANIFEST).is_file()
    assert not (small_dataset / LEGACY_MANIFEST).exists()


def test_pandas_reads_the_folder(small_dataset: Path, rows: pa.Table) -> None:
    import pandas as pd

    frame = pd.read_parquet(small_dataset)
    assert len(frame) == rows.num_rows > 0
    assert list(frame.columns) == rows.column_names
    assert frame["relevance"].tolist() == rows["relevance"].to_pylist()
    assert frame["object_id"].tolist() == rows["object_id"].to_pylist()


def test_pyarrow_dataset_reads_the_folder(small_dataset: Path, rows: pa.Table) -> None:
    table = ds.dataset(small_dataset).to_table()
    assert table.replace_schema_metadata(None).equals(rows)


def test_polars_reads_the_folder(small_dataset: Path, rows: pa.Table) -> None:
    pl = pytest.importorskip("polars")
    frame = pl.scan_parquet(f"{small_dataset}/**/*.parquet").collect()
    assert frame.height == rows.num_rows
    assert frame["relevance"].to_list() == rows["relevance"].to_pylist()


def test_duckdb_reads_the_folder(small_dataset: Path, rows: pa.Table) -> None:
    duckdb = pytest.importorskip("duckdb")
    query = f"SELECT count(*), sum(relevance) FROM read_parquet('{small_dataset}/**/*.parquet')"
    ((count, total),) = duckdb.sql(query).fetchall()
    assert count == rows.num_rows
    assert total == pytest.approx(sum(rows["relevance"].to_pylist()), rel=1e-12)


def test_read_rows_takes_a_path_given_as_a_string(small_dataset: Path, rows: pa.Table) -> None:
    from model.data import read_rows

    table, manifest = read_rows(str(small_dataset))
    assert table.equals(rows)
    assert manifest["counts"]["rows"] == rows.num_rows


def test_a_dataset_with_the_old_manifest_name_is_read_and_resumed(
    small_dataset: Path, rows: pa.Table, tmp_path: Path
) -> None:
    from model.data import read_rows

    old = tmp_path / "old"
    shutil.copytree(small_dataset, old)
    (old / MANIFEST).rename(old / LEGACY_MANIFEST)
    assert manifest_path(old) == old / LEGACY_MANIFEST
    table, manifest = read_rows(old)
    assert table.equals(rows)
    assert manifest["counts"]["rows"] == rows.num_rows
    # Resuming keeps every shard and carries the manifest over to its new name.
    shard = old / "shards" / "part-00000.parquet"
    before = shard.stat().st_mtime_ns
    result = generate_dataset(GenerateConfig(**SMALL), old, progress=False)  # type: ignore[arg-type]
    assert result["last_invocation"]["units_run"] == 0
    assert shard.stat().st_mtime_ns == before
    assert not (old / LEGACY_MANIFEST).exists()
    assert json.loads((old / MANIFEST).read_text())["counts"] == manifest["counts"]
    assert ds.dataset(old).to_table().replace_schema_metadata(None).equals(rows)


def test_an_old_dataset_of_another_configuration_is_refused(
    small_dataset: Path, tmp_path: Path
) -> None:
    from counterfactual import DatasetError

    old = tmp_path / "old"
    shutil.copytree(small_dataset, old)
    (old / MANIFEST).rename(old / LEGACY_MANIFEST)
    other = GenerateConfig(**{**SMALL, "seed": 99})  # type: ignore[arg-type]
    with pytest.raises(DatasetError, match="seed differs"):
        generate_dataset(other, old, progress=False)
    assert (old / LEGACY_MANIFEST).is_file()  # left as it was
