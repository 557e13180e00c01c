"""Reading the columns of ``episodes.csv`` files that ``baselines.compare`` wrote, for the
tables made from them afterwards (:mod:`baselines.breakdown`, :mod:`baselines.standing`)."""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path


class EpisodesFileError(ValueError):
    """An episodes file that cannot be read; the message names it (and the line)."""


def read_columns(paths: Sequence[Path], columns: Sequence[str]) -> list[tuple[str, ...]]:
    """The ``columns`` of every row of the files, in order, as one list."""
    rows: list[tuple[str, ...]] = []
    for path in paths:
        try:
            with path.open(newline="") as f:
                reader = csv.DictReader(f)
                missing = [c for c in columns if c not in (reader.fieldnames or ())]
                if missing:
                    raise EpisodesFileError(f"{path}: not an episodes.csv of baselines.compare "
                                            f"(no column {', '.join(missing)})")
                for row in reader:
                    values = tuple(row[c] for c in columns)
                    if None in values:
                        raise EpisodesFileError(f"{path}, line {reader.line_num}: too few fields")
                    rows.append(values)
        except (OSError, UnicodeDecodeError) as exc:
            reason = exc.strerror if isinstance(exc, OSError) else "not a text file"
            raise EpisodesFileError(f"{path}: {reason}") from None
    return rows
