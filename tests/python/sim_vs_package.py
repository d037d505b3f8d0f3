"""postcapture-sim (the standalone executable) against the Python package: the
same scenario, impact and fixed-step integrator give the same time histories to
1e-9. Run by ctest with the executable's path: python sim_vs_package.py EXE."""

import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from postcapture import _core
from postcapture.scenario import scenario_path


def main(exe: str) -> int:
    failures = 0
    for scenario in ("scenario1", "scenario3"):
        path = scenario_path(scenario)
        with tempfile.TemporaryDirectory() as tmp:
            csv = Path(tmp) / "run.csv"
            subprocess.run([exe, str(path), "--integrator", "rk4", "--step", "1e-3", "--t-end", "3",
                            "--output-rate", "20", "--impact", "hard", "--control", "on", "--out", str(csv)],
                           check=True)
            header = csv.read_text().splitlines()[0].split(",")
            exe_table = np.loadtxt(csv, delimiter=",", skiprows=1)
        r = _core.run_scenario(_core.load_scenario(str(path)), impact="hard", control=True, t_end=3.0,
                               output_rate=20.0, integrator="rk4", step=1e-3)
        table = np.asarray(r.table)
        same_columns = list(r.columns) == header
        diff = np.abs(exe_table - table) / np.maximum(1.0, np.abs(table)) if same_columns else np.inf
        worst = float(np.max(diff))
        print(f"{scenario}: {table.shape[0]} rows x {table.shape[1]} columns, worst relative difference {worst:.3g}")
        if not same_columns or table.shape != exe_table.shape or worst > 1e-9:
            failures += 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
