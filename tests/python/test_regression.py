"""Regression check of the scenario summaries against values stored in
``regression_summaries.json``.

The stored values are written by ``python tests/python/test_regression.py --update``,
which refuses to write them unless every run passes its physics checks first: the
impact loses kinetic energy, the Jacobi integral never rises in an uncontrolled run
and the applied torques' work accounts for every rise in a controlled one, and the
same run without structural damping conserves the Jacobi integral.
"""

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from postcapture import pipeline
from postcapture.scenario import every_beam, load_scenario

STORE = Path(__file__).with_name("regression_summaries.json")
T_END = 60.0
# (scenario, impact, controlled, geometric stiffening): both beam models.
CASES = [(s, impact, control, stiffening) for s in ("scenario1", "scenario2", "scenario3")
         for impact in ("soft", "hard") for control in (False, True) for stiffening in (True, False)]
# Summaries move by up to ~1e-4 when the numerics change at round-off level (the
# adaptive integrator then takes other steps, and the straight-arm passages of
# scenario 3 amplify it); any change of the modelled physics moves them far more.
REL_TOL = 1e-3
KEYS = ("peak_span_moment_Nm", "peak_root_moment_Nm", "peak_modal_root_moment_Nm", "peak_tip_deflection_m", "attitude_drift_deg", "joint_excursion_deg",
        "peak_torque_Nm", "energy_J")


def case_name(case):
    scenario, impact, control, stiffening = case
    return f"{scenario}_{impact}_{'controlled' if control else 'uncontrolled'}{'' if stiffening else '_linear'}"


def numbers(tree, prefix=""):
    """The numeric leaves of a summary, by dotted key."""
    if isinstance(tree, dict):
        out = {}
        for k, v in tree.items():
            out.update(numbers(v, f"{prefix}{k}."))
        return out
    return {prefix[:-1]: float(tree)}


def run_case(case):
    scenario, impact, control, stiffening = case
    return pipeline.run(scenario, impact=impact, control=control, t_end=T_END, geometric_stiffening=stiffening)


def summary_values(run_):
    s = pipeline.summary(run_)
    return numbers({k: s[k] for k in KEYS})


def physics_checks(case, run_):
    """Raises AssertionError if the run breaks a conservation law."""
    ir = run_.result.impact_result
    assert ir.kinetic_after <= ir.kinetic_before * (1 + 1e-12), "impact gained kinetic energy"
    jacobi = run_.dataset["jacobi"].values
    scale = max(abs(jacobi[0]), ir.kinetic_after, 1e-12)
    # Tolerances: ten times the integrator's relative tolerance (1e-8 in the files).
    if not case[2]:
        assert np.all(np.diff(jacobi) <= 1e-7 * scale), "uncontrolled Jacobi integral rose"
    else:
        assert pipeline.summary(run_)["energy_J"]["dissipated"] >= -1e-6 * scale, "energy created"
    if not case[2]:
        # Without damping, at tight tolerances, so that the integrator's error is small.
        overrides = {**every_beam(case[0], "damping_ratio", 0.0), "simulation.rtol": 1e-11, "simulation.atol": 1e-13}
        undamped = pipeline.run(load_scenario(case[0], overrides), impact=case[1], control=False,
                                t_end=T_END, geometric_stiffening=case[3]).dataset["jacobi"].values
        assert np.ptp(undamped) <= 1e-6 * max(abs(undamped[0]), scale), "undamped Jacobi integral drifted"


def load_store():
    if not STORE.exists():
        pytest.fail(f"{STORE.name} is missing: run python {Path(__file__).name} --update")
    return json.loads(STORE.read_text())


@pytest.mark.parametrize("case", CASES, ids=case_name)
def test_summary_matches_stored_values(case):
    stored = load_store()["cases"][case_name(case)]
    current = summary_values(run_case(case))
    assert set(current) == set(stored)
    # Energy differences (dissipated, control work) are judged against the energy
    # itself, within the integrator's error: in scenario 3's hard controlled run the
    # dissipated energy (133 J, a difference of 13.7 kJ energies) moves by 0.08-0.2 J,
    # 1.5e-5 of the energy, when the tolerance is halved or the numerics change at
    # round-off level.
    energy_scale = max(abs(stored["energy_J.initial"]), abs(stored["energy_J.final"]))
    for key, value in stored.items():
        abs_tol = REL_TOL * 5e-2 * energy_scale if key.startswith("energy_J.") else 1e-8
        assert math.isclose(current[key], value, rel_tol=REL_TOL, abs_tol=abs_tol), \
            f"{case_name(case)}: {key} = {current[key]!r}, stored {value!r}"


if __name__ == "__main__" and "--update" in sys.argv:
    cases = {}
    for case in CASES:
        run_ = run_case(case)
        physics_checks(case, run_)
        cases[case_name(case)] = summary_values(run_)
        print(f"{case_name(case)}: physics checks passed", flush=True)
    STORE.write_text(json.dumps({"t_end_s": T_END, "cases": cases}, indent=1, sort_keys=True) + "\n")
    print(f"wrote {STORE}")
