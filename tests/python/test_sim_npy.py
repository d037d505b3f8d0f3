"""postcapture-sim's .npy output: numpy.load reads the CSV's columns (names and
doubles, bit for bit) from it, across the chunks of a streamed run."""

import subprocess
import sysconfig
from pathlib import Path

import numpy as np
from numpy.lib import recfunctions

from postcapture.scenario import scenario_path

SIM = Path(sysconfig.get_path("scripts")) / "postcapture-sim"  # installed with the package


def run(*args):
    subprocess.run([str(SIM), str(scenario_path("scenario1")), *args], check=True, timeout=120)


def test_npy_holds_the_csv_values(tmp_path):
    # 12 001 rows: two chunks of the streamed run.
    flags = ["--t-end", "12", "--output-rate", "1000"]
    run(*flags, "--out", str(tmp_path / "run.csv"))
    run(*flags, "--out", str(tmp_path / "run.npy"))
    run(*flags, "--format", "npy", "--out", str(tmp_path / "folder"))  # a folder: the file named by the run
    header = (tmp_path / "run.csv").read_text().split("\n", 1)[0].split(",")
    csv = np.loadtxt(tmp_path / "run.csv", delimiter=",", skiprows=1)
    for name in ("run.npy", "folder/scenario1_hard_flexible_uncontrolled.npy"):
        records = np.load(tmp_path / name)
        assert list(records.dtype.names) == header
        table = recfunctions.structured_to_unstructured(records)
        assert table.dtype == np.float64 and table.shape == csv.shape == (12001, len(header))
        assert np.array_equal(table.view(np.uint64), csv.view(np.uint64))
    assert not list(tmp_path.glob("*.partial"))


def test_npy_to_standard_output_is_refused():
    r = subprocess.run([str(SIM), str(scenario_path("scenario1")), "--format", "npy"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "--out" in r.stderr
