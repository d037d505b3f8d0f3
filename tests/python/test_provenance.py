"""The commit in the outputs' provenance: the checkout's when the package runs from
it, the one its build recorded (the COMMIT file CMakeLists.txt writes) when it is
installed, even inside some other checkout; "unknown" only when neither is known.
(test_wheel.py checks that a wheel built from this checkout records its commit.)"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import postcapture
from postcapture import provenance

PACKAGE = Path(postcapture.__file__).resolve().parent


def checkout_commit(folder) -> str:
    """HEAD of the checkout holding ``folder``, "+dirty" if its tracked files changed."""
    def git(*args):
        return subprocess.run(["git", "-C", str(folder), *args], capture_output=True, text=True, check=True)

    dirty = subprocess.run(["git", "-C", str(folder), "diff", "--quiet", "HEAD"]).returncode != 0
    return git("rev-parse", "HEAD").stdout.strip() + ("+dirty" if dirty else "")


def test_run_from_a_checkout_the_commit_is_the_checkouts():
    tracked = subprocess.run(["git", "-C", str(PACKAGE), "ls-files", "--error-unmatch", "provenance.py"],
                             capture_output=True)
    if tracked.returncode != 0:
        pytest.skip("the package is installed here, not run from a checkout")
    assert provenance.commit() == checkout_commit(PACKAGE)


def installed_commit(site: Path, stamp: str | None) -> str:
    """The commit a copy of the package installed in ``site`` reports, with
    ``stamp`` as its COMMIT file (None: none)."""
    copy = site / "postcapture"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__", "COMMIT"))
    if stamp is not None:
        (copy / "COMMIT").write_text(stamp + "\n")
    env = {**os.environ, "PYTHONPATH": str(site)}
    r = subprocess.run([sys.executable, "-c", "from postcapture import provenance; print(provenance.commit())"],
                       capture_output=True, text=True, env=env, cwd=site, timeout=120, check=True)
    return r.stdout.strip()


def test_an_installed_package_reports_the_commit_its_build_recorded(tmp_path):
    assert installed_commit(tmp_path / "site", "0123abcd") == "0123abcd"
    assert installed_commit(tmp_path / "bare", None) == "unknown"


def test_an_installed_package_inside_another_checkout_ignores_that_checkout(tmp_path):
    """A virtual environment inside a clone: the clone's HEAD is not what was built."""
    clone = tmp_path / "clone"
    clone.mkdir()
    subprocess.run(["git", "init", "-q", str(clone)], check=True)
    subprocess.run(["git", "-C", str(clone), "-c", "user.name=x", "-c", "user.email=x@example.com",
                    "commit", "-q", "--allow-empty", "-m", "x"], check=True)
    assert installed_commit(clone / ".venv" / "site", "0123abcd") == "0123abcd"
