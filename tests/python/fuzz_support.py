"""Running a fuzzer script (scenario_fuzz.py, urdf_fuzz.py) in a child process,
so that a crash shows as one, and reading its JSON summary."""

import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def run_fuzzer(script: str, seed: int, count: int) -> dict:
    """The summary of ``script`` over ``count`` cases from ``seed``; fails the
    calling test if the fuzzer died or reported a finding."""
    proc = subprocess.run([sys.executable, str(HERE / script), "--seed", str(seed), "--count", str(count)],
                          capture_output=True, text=True, timeout=600, cwd=HERE)
    last = proc.stderr.strip().splitlines()[-1:] or ["before the first case"]
    assert proc.returncode == 0, f"the fuzzer died with status {proc.returncode} at {last[0]}: {proc.stderr[-2000:]}"
    summary = json.loads(proc.stdout)
    assert summary["findings"] == [], json.dumps(summary["findings"], indent=1)
    return summary
