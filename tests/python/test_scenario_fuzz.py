"""A seeded sample of the scenario-file fuzzer (scenario_fuzz.py) in a child
process: no crash, no hang, no unlabelled error, no run that gains energy.
``make fuzz`` runs many more cases."""

import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def test_fuzzed_scenarios_never_crash_hang_or_mislead():
    proc = subprocess.run([sys.executable, str(HERE / "scenario_fuzz.py"), "--seed", "11", "--count", "1500"],
                          capture_output=True, text=True, timeout=600, cwd=HERE)
    last = proc.stderr.strip().splitlines()[-1:] or ["before the first case"]
    assert proc.returncode == 0, f"the fuzzer died with status {proc.returncode} at {last[0]}: {proc.stderr[-2000:]}"
    summary = json.loads(proc.stdout)
    assert summary["findings"] == [], json.dumps(summary["findings"], indent=1)
    # The sample reaches both the reader's rejections and whole runs.
    assert summary["outcomes"].get("rejected", 0) > 500 and summary["outcomes"].get("ok", 0) > 100, summary
