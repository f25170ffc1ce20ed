"""Writing result files: atomically (a failure leaves the old file, never a truncated one), in the format the
extension names (CSV, JSON, Parquet)."""

from __future__ import annotations

import csv
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import IO

import numpy as np

__all__ = ["atomic_write", "FileFormatError", "TABLE_FORMATS", "write_table"]


class FileFormatError(ValueError):
    """An output whose format cannot be written here (a missing library)."""


def atomic_write(path: str | Path, write: Callable[[IO], object], binary: bool = False) -> Path:
    """Write ``path`` through ``write(file)`` into a temporary file beside it, then move it into place:
    a failure leaves the old file (or none), never a truncated one."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    try:
        with open(tmp, "wb" if binary else "w", newline=None if binary else "") as fh:
            write(fh)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


#: the formats of :func:`write_table`, by the extension that names them
TABLE_FORMATS = (".csv", ".json", ".parquet")


def write_table(path: str | Path, columns: dict) -> Path:
    """Write ``columns`` (name -> equal-length sequence) to ``path``, atomically, in the format its extension
    names (:data:`TABLE_FORMATS`; another extension is refused): CSV, JSON (one object, column name -> list
    of values) or Parquet (pyarrow, the optional extra ``hpmodel[parquet]``)."""
    suffix = Path(path).suffix.lower()
    if suffix not in TABLE_FORMATS:
        raise FileFormatError(
            f"{path}: the extension {suffix or '(none)'!r} names no table format; use {', '.join(TABLE_FORMATS)}"
        )
    if suffix == ".json":
        plain = {k: np.asarray(v, dtype=object).tolist() if not isinstance(v, list) else v for k, v in columns.items()}
        return atomic_write(path, lambda fh: json.dump(plain, fh))
    if suffix == ".parquet":
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            raise FileFormatError(
                "Parquet output needs pyarrow: pip install 'hpmodel[parquet]' (or write .csv)"
            ) from None
        table = pa.table({k: list(v) if not isinstance(v, np.ndarray) else v for k, v in columns.items()})
        return atomic_write(path, lambda fh: pq.write_table(table, fh), binary=True)

    def write(fh):
        w = csv.writer(fh)
        w.writerow(list(columns))
        w.writerows(
            zip(*[np.asarray(v, dtype=object).tolist() if not isinstance(v, list) else v for v in columns.values()])
        )

    return atomic_write(path, write)
