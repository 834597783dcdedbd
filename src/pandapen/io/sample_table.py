"""A drawing's samples on disk: Parquet (compact, exact) or CSV (text), read back alike.

``pandapen draw`` writes its 1 kHz samples as drawing.parquet when pyarrow is installed
(the ``table`` extra): float64 columns, exact, their bytes split into streams and
compressed with zstd (a quarter to a third of the CSV's size), in row groups a reader
takes one at a time; ``pen_down`` and ``stroke`` as the integers they are. Any Parquet
reader opens it (pyarrow, pandas, polars, DuckDB). drawing.csv, the same columns
as text at 12 significant digits, is what ``--table csv`` asks for and what a machine
without pyarrow gets. drawing.json names the file (``sample_table``); a folder that does
not (written before the choice) has drawing.csv.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import InvalidParameterError
from pandapen.io.export import atomic_path, checked_table, write_csv

__all__ = [
    "SAMPLE_TABLES",
    "TABLE_FORMATS",
    "read_samples",
    "sample_table_name",
    "samples_path",
    "table_format",
    "write_samples",
]

TABLE_FORMATS = ("auto", "parquet", "csv")
"""How a drawing's samples are written: ``auto`` is Parquet when pyarrow is installed."""

SAMPLE_TABLES = {"parquet": "drawing.parquet", "csv": "drawing.csv"}
"""The samples' file in a drawing folder, by format."""

INTEGER_COLUMNS = ("pen_down", "stroke")
"""Columns that hold whole numbers: Parquet keeps them as 32-bit integers."""

ROW_GROUP_ROWS = 65_536
"""Rows per Parquet row group (about a minute of drawing at 1 kHz): what a reader that
streams takes at a time."""


def table_format(requested: str = "auto") -> str:
    """The format a drawing's samples are written in: ``"parquet"`` or ``"csv"``.

    Raises:
        InvalidParameterError: If ``requested`` is not one of ``TABLE_FORMATS``, or is
            ``"parquet"`` where pyarrow is not installed.
    """
    if requested not in TABLE_FORMATS:
        raise InvalidParameterError("table", requested, " or ".join(TABLE_FORMATS))
    has_pyarrow = importlib.util.find_spec("pyarrow") is not None
    if requested == "parquet" and not has_pyarrow:
        raise InvalidParameterError(
            "table", requested, "csv, or parquet with pyarrow installed (pip install pyarrow)"
        )
    if requested == "auto":
        return "parquet" if has_pyarrow else "csv"
    return requested


def sample_table_name(metadata: dict[str, Any]) -> str:
    """The samples' file a drawing.json names (drawing.csv where it names none).

    Raises:
        InvalidParameterError: If it names another file.
    """
    name = metadata.get("sample_table", SAMPLE_TABLES["csv"])
    if name not in SAMPLE_TABLES.values():
        raise InvalidParameterError(
            "drawing.json", f"sample_table {name!r}", " or ".join(SAMPLE_TABLES.values())
        )
    return str(name)


def samples_path(folder: Path | str) -> Path:
    """The samples' file of a drawing folder, as its drawing.json names it.

    Raises:
        InvalidParameterError: If drawing.json is missing, unreadable, or names another file.
    """
    import json

    where = Path(folder)
    try:
        metadata = json.loads((where / "drawing.json").read_text())
    except (OSError, ValueError) as exc:
        raise InvalidParameterError(
            "OUT_DIR", str(where), f"a readable drawing.json ({exc})"
        ) from None
    return where / sample_table_name(metadata if isinstance(metadata, dict) else {})


def write_samples(path: Path | str, header: Sequence[str], table: FloatArray) -> Path:
    """Write a table of samples, atomically, in the format its suffix names.

    Args:
        path: Destination, ending in ``.parquet`` or ``.csv``.
        header: Column names.
        table: Values, shape (rows, len(header)), all finite.

    Returns:
        The path written.

    Raises:
        InvalidParameterError: If the suffix or the table's shape is wrong.
        OutputError: If a value is not finite, or the file cannot be written.
    """
    target = Path(path)
    if target.suffix == ".csv":
        return write_csv(target, header, table)
    if target.suffix != ".parquet":
        raise InvalidParameterError("path", str(target), "a .parquet or .csv file")
    import pyarrow as pa
    import pyarrow.parquet as pq

    values = checked_table(target, header, table)
    columns = {
        name: values[:, j].astype(np.int32) if name in INTEGER_COLUMNS else values[:, j]
        for j, name in enumerate(header)
    }
    with atomic_path(target) as temporary:
        pq.write_table(
            pa.table(columns), temporary, compression="zstd", row_group_size=ROW_GROUP_ROWS,
            # A float's bytes split into streams compress 2x better than the floats whole
            # (the joints move smoothly: their high bytes repeat); no dictionary for them.
            use_dictionary=[name for name in header if name in INTEGER_COLUMNS],
            use_byte_stream_split=[name for name in header if name not in INTEGER_COLUMNS],
        )  # fmt: skip
    return target


def read_samples(
    path: Path | str, columns: Sequence[str] | None = None
) -> tuple[list[str], FloatArray]:
    """The column names and values (float64) of a table ``write_samples`` wrote.

    Args:
        path: A .parquet or .csv table.
        columns: The columns wanted, those of them the table has, in its order (all by
            default): only these are read.

    Raises:
        OSError: If the file cannot be read.
        ValueError: If it is not a table of numbers.
    """
    source = Path(path)
    if source.suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq

        try:
            table = pq.ParquetFile(source)
            schema = table.schema_arrow
            kept = [n for n in schema.names if columns is None or n in columns]
            types = [schema.field(name).type for name in kept]
            if not kept or not all(
                pa.types.is_integer(kind) or pa.types.is_floating(kind) for kind in types
            ):
                raise ValueError("a Parquet table of numbers expected")
            # Row group by row group into one array: the file's columns are never held
            # whole beside it.
            values = np.empty((table.metadata.num_rows, len(kept)))
            row = 0
            for group in range(table.num_row_groups):
                read = table.read_row_group(group, columns=kept)
                for j, column in enumerate(read.columns):
                    values[row : row + read.num_rows, j] = column.to_numpy()
                row += read.num_rows
                del read
        except (pa.ArrowException, KeyError) as exc:  # KeyError: a name given twice
            raise ValueError(f"not a Parquet table: {exc}") from None
        return kept, values
    with source.open() as stream:
        header = stream.readline().strip().split(",")
        first = stream.readline().strip().split(",")
    if len(first) != len(header):
        raise ValueError(f"rows of {len(first)} values under a header of {len(header)} names")
    kept_at = [j for j, name in enumerate(header) if columns is None or name in columns]
    if not kept_at:
        raise ValueError("none of the columns asked for")
    table = np.loadtxt(source, delimiter=",", skiprows=1, ndmin=2, usecols=kept_at)
    return [header[j] for j in kept_at], table
