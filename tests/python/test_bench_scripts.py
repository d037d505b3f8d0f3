"""The benchmark scripts still run against the package: each, in its quickest
form, exits cleanly and prints its summary line. They are not otherwise run by
the test command, and a change of the results' interface once broke one unseen.
Their numbers are not checked here (they are timings; see bench/)."""

import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # the bench scripts: make check

BENCH = Path(__file__).resolve().parents[2] / "bench"


@pytest.mark.parametrize("script, args, needs, summary", [
    ("bench_exudyn.py", ["--quick", "--repeats", "1"], "exudyn", "CPU ANCF/ours at equal accuracy:"),
    ("bench_campaign.py", ["--cases", "10", "--rounds", "1"], "dask.distributed", "ratio Dask / pool"),
])
def test_bench_script_runs(script, args, needs, summary):
    pytest.importorskip(needs)
    done = subprocess.run([sys.executable, str(BENCH / script), *args], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert summary in done.stdout, done.stdout[-2000:]
