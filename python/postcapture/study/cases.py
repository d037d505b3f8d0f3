"""The registry of the study's runs: which cases the report needs and their keys.

A case is a scenario file with an impact (hard or soft), with or without control,
and at most a few values changed (mode count, damping, bending shapes, impact
model). Every case runs twice: with geometric stiffening (its key as below, the
engine's default beams) and with the paper's linear beams (its key + ``LINEAR``,
as a run's file stem marks them); the mode study in the default (fitted) shapes
runs with stiffened beams only, up to the converged count.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..scenario import every_beam

MODES = (1, 2, 3, 4)  # modes per beam of the mode-count study
# Output rate of the mode-count runs: the 4th bending mode of an SRMS boom is at
# 5.5 Hz, so the files' 10 Hz would undersample its peaks.
MODE_OUTPUT_RATE = 50.0
LINEAR = "_linear"  # key suffix of the runs with the paper's linear beams (as run_stem's)
# The paper's cases: each scenario with the controls it is run with (scenario 1
# is uncontrolled in the paper), each with a hard and a soft impact.
MAIN_CASES = (("scenario1", (False,)), ("scenario2", (False, True)), ("scenario3", (False, True)))
IMPACTS = ("hard", "soft")
MODE_STUDY_SCENARIOS = ("scenario1", "scenario3")
# Shapes per beam of the study in the default (fitted) shapes; the last is the
# converged count the comparison states (4 are within 2 % of it:
# tests/python/test_fitted_shapes.py).
FITTED_SHAPES = (*MODES, 8)
CONVERGED_SHAPES = FITTED_SHAPES[-1]


@dataclass
class CaseSpec:
    """One case: scenario, variant, and every beam's mode count, damping ratio or
    bending shapes when they differ from its file's."""

    key: str
    scenario: str
    impact: str
    control: bool = False
    impact_model: str = "flexible"
    modes: int | None = None
    damping: float | None = None
    output_rate: float | None = None   # Hz; None: the file's
    geometric_stiffening: bool = False  # False: the paper's linear beams
    bending_shapes: str | None = None   # None: the file's (the paper's clamped-free modes)

    def overrides(self) -> dict:
        """The scenario overrides of this case."""
        out = {}
        if self.modes is not None:
            out.update(every_beam(self.scenario, "modes_z", self.modes))
        if self.damping is not None:
            out.update(every_beam(self.scenario, "damping_ratio", self.damping))
        if self.bending_shapes is not None:
            out.update(every_beam(self.scenario, "bending_shapes", self.bending_shapes))
        return out


def run_key(scenario: str, impact: str, control: bool) -> str:
    """Key of a main case, e.g. ``scenario1_hard_uncontrolled``."""
    return f"{scenario}_{impact}_{'controlled' if control else 'uncontrolled'}"


def main_keys():
    """(scenario, impact, control, key) of every main case, in the report's order."""
    return [(scenario, impact, control, run_key(scenario, impact, control))
            for scenario, controls in MAIN_CASES for control in controls for impact in IMPACTS]


def mode_key(scenario: str, n: int) -> str:
    """Run key of the hard-impact run of ``scenario`` with ``n`` modes per beam
    (one mode is the main case)."""
    return run_key(scenario, "hard", False) if n == 1 else f"{scenario}_hard_modes{n}"


def fitted_key(scenario: str, n: int) -> str:
    """Run key of the hard-impact run of ``scenario`` with ``n`` fitted shapes per beam."""
    return f"{scenario}_hard_fitted{n}"


def all_cases() -> list[CaseSpec]:
    """Every case the report needs, linear beams first, then the same stiffened,
    then the mode study in the fitted shapes."""
    cases = [CaseSpec(key, scenario, impact, control) for scenario, impact, control, key in main_keys()]
    cases.append(CaseSpec("scenario1_hard_rigid_impact", "scenario1", "hard", impact_model="rigid"))
    cases.append(CaseSpec("scenario1_hard_undamped", "scenario1", "hard", damping=0.0))
    cases += [CaseSpec(mode_key(name, n), name, "hard", modes=n, output_rate=MODE_OUTPUT_RATE)
              for name in MODE_STUDY_SCENARIOS for n in MODES[1:]]
    linear = [replace(spec, key=spec.key + LINEAR) for spec in cases]
    stiffened = [replace(spec, geometric_stiffening=True) for spec in cases]
    fitted = [CaseSpec(fitted_key(name, n), name, "hard", modes=n, output_rate=MODE_OUTPUT_RATE,
                       geometric_stiffening=True, bending_shapes="fitted")
              for name in MODE_STUDY_SCENARIOS for n in FITTED_SHAPES]
    return linear + stiffened + fitted


def beam_view(runs: dict, stiffened: bool) -> dict:
    """The runs of one beam model, by the keys of the paper's (linear) cases."""
    if stiffened:
        return {k: r for k, r in runs.items() if not k.endswith(LINEAR)}
    return {k[:-len(LINEAR)]: r for k, r in runs.items() if k.endswith(LINEAR)}
