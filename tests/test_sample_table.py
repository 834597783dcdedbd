"""A drawing's samples as Parquet or CSV: exact, compact, refused when bad, read back alike."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from conftest import drawn_folder
from pandapen.io import (
    SAMPLE_TABLES,
    TABLE_FORMATS,
    read_drawing_folder,
    read_planned,
    read_samples,
    sample_table_name,
    samples_path,
    table_format,
    write_samples,
)
from pandapen.run.journal import drawing_hash
from pandapen_cli.main import cli

pq = pytest.importorskip("pyarrow.parquet")

HEADER = ["t", "q1", "q2", "pen_down", "stroke", "contact"]


def samples(rng: np.random.Generator, rows: int = 2000) -> np.ndarray:
    """A table like a drawing's: smooth joints, whole-number pen state and stroke."""
    t = np.arange(rows) / 1000.0
    stroke = np.repeat(np.arange(-1, 9), rows // 10)[:rows].astype(np.float64)
    return np.column_stack(
        [t, np.sin(t) + rng.normal(0, 1e-3, rows), np.cos(3 * t), stroke >= 0, stroke,
         rng.uniform(0, 1, rows)]
    )  # fmt: skip


def test_parquet_gives_back_every_value_exactly(tmp_path: Path, rng: np.random.Generator) -> None:
    table = samples(rng)
    header, back = read_samples(write_samples(tmp_path / "drawing.parquet", HEADER, table))
    assert header == HEADER
    np.testing.assert_array_equal(back, table)
    assert back.dtype == np.float64


def test_csv_gives_back_twelve_significant_digits(tmp_path: Path, rng: np.random.Generator) -> None:
    table = samples(rng)
    header, back = read_samples(write_samples(tmp_path / "drawing.csv", HEADER, table))
    assert header == HEADER
    np.testing.assert_allclose(back, table, rtol=1e-11, atol=1e-15)


def test_parquet_keeps_whole_numbers_as_integers_and_splits_the_floats_bytes(
    tmp_path: Path, rng: np.random.Generator
) -> None:
    path = write_samples(tmp_path / "drawing.parquet", HEADER, samples(rng))
    schema = pq.read_schema(path)
    assert str(schema.field("stroke").type) == "int32"
    assert str(schema.field("pen_down").type) == "int32"
    assert str(schema.field("q1").type) == "double"
    column = pq.ParquetFile(path).metadata.row_group(0).column(HEADER.index("q1"))
    assert "BYTE_STREAM_SPLIT" in column.encodings
    assert column.compression == "ZSTD"


def test_a_table_with_a_value_not_finite_is_not_written(
    tmp_path: Path, rng: np.random.Generator
) -> None:
    table = samples(rng)
    table[5, 1] = np.nan
    with pytest.raises(pp.OutputError, match="not finite"):
        write_samples(tmp_path / "drawing.parquet", HEADER, table)
    assert list(tmp_path.iterdir()) == []


def test_a_table_of_the_wrong_shape_or_suffix_is_refused(
    tmp_path: Path, rng: np.random.Generator
) -> None:
    with pytest.raises(pp.InvalidParameterError, match="values for 5 columns"):
        write_samples(tmp_path / "drawing.parquet", HEADER[:5], samples(rng))
    with pytest.raises(pp.InvalidParameterError, match=r"a \.parquet or \.csv file"):
        write_samples(tmp_path / "drawing.txt", HEADER, samples(rng))
    assert list(tmp_path.iterdir()) == []


def test_a_file_that_is_not_a_parquet_table_of_numbers_is_a_value_error(tmp_path: Path) -> None:
    import pyarrow as pa

    (tmp_path / "text.parquet").write_text("t,q1\n0,1\n")
    with pytest.raises(ValueError, match="not a Parquet table"):
        read_samples(tmp_path / "text.parquet")
    pq.write_table(pa.table({"t": [0.0, 1.0], "name": ["a", "b"]}), tmp_path / "names.parquet")
    with pytest.raises(ValueError, match="of numbers"):
        read_samples(tmp_path / "names.parquet")


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_only_the_columns_asked_for_are_read(
    tmp_path: Path, rng: np.random.Generator, suffix: str
) -> None:
    table = samples(rng)
    path = write_samples(tmp_path / f"drawing{suffix}", HEADER, table)
    header, back = read_samples(path, columns=("stroke", "q1", "not_there"))
    assert header == ["q1", "stroke"]  # the table's order
    np.testing.assert_allclose(back, table[:, [1, 4]], rtol=1e-11, atol=1e-15)


def test_a_csv_whose_rows_do_not_match_its_header_is_a_value_error(tmp_path: Path) -> None:
    (tmp_path / "drawing.csv").write_text("t,q1\n0,1,2\n1,2,3\n")
    with pytest.raises(ValueError, match="rows of 3 values under a header of 2"):
        read_samples(tmp_path / "drawing.csv", columns=("t",))


def test_auto_is_parquet_with_pyarrow_and_csv_without(monkeypatch: pytest.MonkeyPatch) -> None:
    assert table_format("auto") == "parquet"
    assert table_format("csv") == "csv"
    found = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name: None if name == "pyarrow" else found(name)
    )
    assert table_format("auto") == "csv"
    with pytest.raises(pp.InvalidParameterError, match="pip install pyarrow"):
        table_format("parquet")


def test_an_unknown_format_is_refused_with_the_known_ones() -> None:
    with pytest.raises(pp.InvalidParameterError, match="auto or parquet or csv"):
        table_format("hdf5")


def test_the_commands_choices_are_the_librarys_formats() -> None:
    from pandapen_cli.draw_command import draw

    (option,) = [p for p in draw.params if p.name == "table"]
    assert tuple(option.type.choices) == TABLE_FORMATS  # type: ignore[attr-defined]


def test_drawing_json_names_only_a_samples_file_of_the_folder() -> None:
    assert sample_table_name({}) == "drawing.csv"  # folders written before the choice
    assert sample_table_name({"sample_table": "drawing.parquet"}) == "drawing.parquet"
    with pytest.raises(pp.InvalidParameterError, match=r"drawing\.parquet or drawing\.csv"):
        sample_table_name({"sample_table": "../../etc/passwd"})


@pytest.fixture(scope="module")
def both_tables(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """'I' drawn twice, the samples as Parquet (the default) and as CSV."""
    arguments = ("--text", "I", "--height", "0.03", "--robot", "fr3")
    parquet = drawn_folder(tmp_path_factory.mktemp("parquet"), *arguments)
    csv = drawn_folder(tmp_path_factory.mktemp("csv"), *arguments, "--table", "csv")
    return parquet, csv


def test_draw_writes_parquet_by_default_and_csv_on_request(
    both_tables: tuple[Path, Path],
) -> None:
    parquet, csv = both_tables
    assert (parquet / "drawing.parquet").is_file()
    assert not (parquet / "drawing.csv").exists()
    assert json.loads((parquet / "drawing.json").read_text())["sample_table"] == "drawing.parquet"
    assert samples_path(csv) == csv / "drawing.csv"
    assert not (csv / "drawing.parquet").exists()
    assert (parquet / "drawing.parquet").stat().st_size < 0.4 * (csv / "drawing.csv").stat().st_size


def test_both_folders_read_back_as_the_same_plan(both_tables: tuple[Path, Path]) -> None:
    parquet, csv = both_tables
    _, header, from_parquet = read_drawing_folder(parquet)
    _, header_csv, from_csv = read_drawing_folder(csv)
    assert header == header_csv
    np.testing.assert_allclose(from_parquet, from_csv, rtol=1e-11, atol=1e-12)
    a, b = read_planned(parquet), read_planned(csv)
    np.testing.assert_allclose(a.q_rad, b.q_rad, rtol=0, atol=1e-11)
    assert a.stroke is not None
    assert b.stroke is not None
    np.testing.assert_array_equal(a.stroke, b.stroke)


def test_the_journals_hash_covers_the_parquet_samples(
    both_tables: tuple[Path, Path], tmp_path: Path
) -> None:
    import shutil

    copy = Path(shutil.copytree(both_tables[0], tmp_path / "copy"))
    before = drawing_hash(copy)
    header, table = read_samples(copy / "drawing.parquet")
    table[10, header.index("q4")] += 1e-6
    write_samples(copy / "drawing.parquet", header, table)
    assert drawing_hash(copy) != before


def test_drawing_again_as_csv_removes_the_parquet_samples(
    both_tables: tuple[Path, Path], tmp_path: Path
) -> None:
    import shutil

    folder = Path(shutil.copytree(both_tables[0], tmp_path / "again"))
    drawn_folder(folder, "--text", "I", "--height", "0.03", "--robot", "fr3", "--table", "csv")
    assert not (folder / "drawing.parquet").exists()
    assert samples_path(folder) == folder / "drawing.csv"


def test_check_reads_a_parquet_folder(both_tables: tuple[Path, Path]) -> None:
    result = CliRunner().invoke(cli, ["check", str(both_tables[0])])
    assert result.exit_code == 0, result.output
    assert "execute would run it" in result.output


def test_a_folder_naming_missing_samples_gets_one_line(
    both_tables: tuple[Path, Path], tmp_path: Path
) -> None:
    import shutil

    folder = Path(shutil.copytree(both_tables[0], tmp_path / "lost"))
    (folder / "drawing.parquet").unlink()
    result = CliRunner().invoke(cli, ["check", str(folder)])
    assert result.exit_code == 2
    assert "drawing.parquet missing" in result.output
    assert "Traceback" not in result.output


def test_the_sample_tables_are_the_drawing_runs_files() -> None:
    from pandapen.io import RUN_FILES

    assert set(SAMPLE_TABLES.values()) <= set(RUN_FILES["drawing"])
