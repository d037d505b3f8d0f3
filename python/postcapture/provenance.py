"""Where an output came from: package version, commit, platform and date."""

from __future__ import annotations

import datetime
import functools
import platform
import subprocess
from pathlib import Path

from . import _core


@functools.lru_cache(maxsize=1)
def commit() -> str:
    """The git commit the package was built from: the COMMIT file that ``make
    build`` writes beside this module, else the commit of the source tree it runs
    from (with "+dirty" if it has local changes), else "unknown"."""
    here = Path(__file__).resolve().parent
    stamp = here / "COMMIT"
    if stamp.is_file():
        return stamp.read_text().strip() or "unknown"
    try:
        head = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=5, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head + ("+dirty" if dirty else "") if head else "unknown"


def provenance() -> dict:
    """Version, commit, Python and platform, and the UTC date, as strings."""
    return {
        "postcapture_version": _core.__version__,
        "commit": commit(),
        "python": platform.python_version(),
        "platform": platform.platform(),
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
    }
