"""The paper's published results as data (``paper.toml`` beside this module).

Each statement the report compares with keeps the paper's words, its number and
unit when it has one, and its place in the paper, so that the report's "Paper"
column and the numbers the report computes against are one record.
"""

from __future__ import annotations

import functools
import tomllib
from dataclasses import dataclass
from pathlib import Path

PAPER_FILE = Path(__file__).resolve().parent / "paper.toml"


@dataclass(frozen=True)
class Statement:
    """One result the paper states: ``stated`` in its words, ``value`` (in
    ``unit``, reached at ``at_s`` seconds when it is a value at a time) and
    ``place``, the figure (or "text") it is read from."""

    key: str
    stated: str
    place: str
    value: float | None = None
    unit: str | None = None
    at_s: float | None = None


def parse_statements(text: str) -> dict[str, Statement]:
    """The statements of a ``paper.toml`` text, by key; a missing or unknown
    field is a ValueError naming the statement."""
    out = {}
    for key, fields in tomllib.loads(text).items():
        try:
            out[key] = Statement(key, **fields)
        except TypeError as error:
            raise ValueError(f"paper statement [{key}]: {error}") from None
    return out


@functools.cache
def statements() -> dict[str, Statement]:
    """The paper's statements, by key (read once)."""
    return parse_statements(PAPER_FILE.read_text())
