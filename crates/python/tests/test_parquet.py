"""roots.parquet: the same values as roots.csv bit for bit; every reader takes either."""

import json
import shutil

import duckdb
import numpy
import pyarrow.parquet
import pytest

import judder
from conftest import SMALL_STUDY, SMALL_SWEEP
from test_sweep import assert_roots_equal, roots_csv


@pytest.fixture(scope="module")
def both(tmp_path_factory):
    out = tmp_path_factory.mktemp("both") / "run"
    judder.sweep(SMALL_SWEEP, out=out, format="both")
    return out


def test_pyarrow_reads_the_csv_values_and_types(both):
    table = pyarrow.parquet.read_table(both / "roots.parquet")
    assert table.column_names == ["speed_hz", "hot_spots", "branch", "sigma", "im", "growth_per_s", "frequency_hz", "certified"]
    assert [str(t) for t in table.schema.types] == ["double", "uint32", "string", "double", "double", "double", "double", "bool"]
    assert_roots_equal(table.to_pandas(), roots_csv(both / "roots.csv"))
    meta = pyarrow.parquet.ParquetFile(both / "roots.parquet").metadata
    assert meta.row_group(0).column(3).compression == "ZSTD"
    assert meta.num_row_groups == 1  # 41 speeds: one unit of 64


def test_the_manifest_records_roots_parquet(both):
    manifest = json.loads((both / "manifest.json").read_text())
    names = [f["name"] for f in manifest["runs"]["sweep"]["files"]]
    assert "roots.parquet" in names and "roots.csv" in names


def test_a_directory_with_only_roots_parquet_reads_the_same(both, tmp_path, cli):
    only = tmp_path / "only"
    judder.sweep(SMALL_SWEEP, out=only, format="parquet")
    assert not (only / "roots.csv").exists()
    assert (only / "roots.parquet").read_bytes() == (both / "roots.parquet").read_bytes()
    assert_roots_equal(judder.read(only).roots, roots_csv(both / "roots.csv"))
    # The CLI's readers take it too.
    for args in [["bands", only], ["plot", only], ["report", only], ["diff", both, only]]:
        done = cli.run(*args)
        assert done.returncode == 0, (args, done.stderr)
    assert (only / "charts").is_dir() and (only / "report.html").exists()
    done = cli.run("sweep", "--format", "parquet", "--out", tmp_path / "cli", "--quiet",
                   _write(tmp_path, SMALL_SWEEP))
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "cli" / "roots.parquet").read_bytes() == (only / "roots.parquet").read_bytes()


def _write(tmp_path, spec):
    path = tmp_path / "sweep.json"
    path.write_text(json.dumps(spec))
    return path


def test_duckdb_queries_roots_parquet(both):
    path = str(both / "roots.parquet")
    worst = duckdb.sql(
        f"select hot_spots, max(growth_per_s) as peak from '{path}' where certified group by hot_spots order by peak desc"
    ).fetchall()
    frame = judder.read(both).roots
    expected = frame[frame["certified"]].groupby("hot_spots")["growth_per_s"].max().sort_values(ascending=False)
    assert [n for n, _ in worst] == list(expected.index)
    assert [g for _, g in worst] == list(expected.values)


def test_a_study_in_parquet_reads_back_like_its_csv(tmp_path):
    csv_run = judder.sweep(SMALL_STUDY, out=tmp_path / "csv")
    parquet_run = judder.sweep(SMALL_STUDY, out=tmp_path / "parquet", format="parquet")
    a, b = csv_run.roots, parquet_run.roots
    for name in a.columns:
        assert numpy.array_equal(a[name].to_numpy(), b[name].to_numpy()), name
    assert parquet_run.bands == csv_run.bands


def test_a_bad_format_is_refused():
    with pytest.raises(judder.JudderError, match="format"):
        judder.sweep(SMALL_SWEEP, format="xlsx")
