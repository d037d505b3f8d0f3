"""Output files that are never half-written."""

from __future__ import annotations

from pathlib import Path


def write_atomically(path, write) -> Path:
    """Call ``write(temporary)`` for a temporary path beside ``path`` (same suffix,
    so that writers choosing a format by it still do), then rename it to ``path``:
    a file of that name is complete or absent, even if the writer fails or the
    process is killed midway (which leaves only the temporary). Returns ``path``."""
    path = Path(path)
    partial = path.with_name(f"{path.stem}.partial{path.suffix}")
    try:
        write(partial)
        partial.replace(path)
    finally:
        partial.unlink(missing_ok=True)
    return path
