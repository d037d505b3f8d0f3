"""The numbers of the report's section on geometric stiffening: how much the
tension of the captured payload stiffens link 2, and how each main case changes
from the paper's linear beams to foreshortening beams.

``linear`` and ``stiffened`` are the runs of each beam model by case key
(``cases.beam_view``).
"""

from __future__ import annotations

import numpy as np

from .. import pipeline
from . import beam_theory, measures, signals
from .agreement import relative_change
from .cases import main_keys, run_key

QUASI_STATIC_WINDOW = 13.0  # s before the first straight-arm passage, where the links bend slowly


def tension_note(linear_run, stiffened_run) -> dict:
    """One case's tension in link 2 just after capture (``measures.arm_tension``),
    its beam-column stiffening, link 2's Euler load, and the two beam models' peak
    deflection before the first straight-arm passage, peak root moment and
    number of straight-arm passages."""
    t = measures.arm_tension(linear_run)
    kl = beam_theory.tension_parameter(t["tension"], t["length"], t["ei"])
    out = {**t, "kl": kl, "ratio": beam_theory.beam_column_ratio(kl),
           "euler": beam_theory.euler_load_clamped_free(t["length"], t["ei"]),
           "crossing": measures.first_straight(linear_run),
           "crossing_stiffened": measures.first_straight(stiffened_run),
           "window": QUASI_STATIC_WINDOW,
           "peak_moment": measures.peak_span_moment(linear_run),
           "peak_moment_stiffened": measures.peak_span_moment(stiffened_run),
           "passages": len(measures.straight_passages(linear_run)),
           "passages_stiffened": len(measures.straight_passages(stiffened_run))}
    tc = out["crossing"]
    if tc is not None:
        def quasi_static_tip(r):
            before = signals.window(measures.history(r, "time"), max(0.0, tc - QUASI_STATIC_WINDOW), tc)
            return np.abs(measures.history(r, "tip_z_link2")[before]).max()
        out.update(tip_before=quasi_static_tip(linear_run), tip_before_stiffened=quasi_static_tip(stiffened_run))
    return out


def tension_notes(linear: dict, stiffened: dict) -> list[dict]:
    """``tension_note`` of the hard, uncontrolled capture of scenarios 1 and 3, with its scenario."""
    notes = []
    for scenario in ("scenario1", "scenario3"):
        key = run_key(scenario, "hard", False)
        notes.append({"scenario": scenario, **tension_note(linear[key], stiffened[key])})
    return notes


def stiffening_rows(linear: dict, stiffened: dict) -> list[dict]:
    """Per main case and quantity: its value with linear and with stiffened beams,
    and the relative change (None where it has no meaning)."""
    rows = []
    for _, _, control, key in main_keys():
        lin, stf = pipeline.summary(linear[key]), pipeline.summary(stiffened[key])
        items = [(f"peak span moment {b} (N m)", lin["peak_span_moment_Nm"][b], stf["peak_span_moment_Nm"][b])
                 for b in lin["peak_span_moment_Nm"]]
        items += [(f"peak tip deflection {b} (m)", lin["peak_tip_deflection_m"][b], stf["peak_tip_deflection_m"][b])
                  for b in lin["peak_tip_deflection_m"]]
        items.append(("first straight arm (s)", measures.first_straight(linear[key]),
                      measures.first_straight(stiffened[key])))
        items.append(("pitch drift (deg)", lin["attitude_drift_deg"]["pitch"], stf["attitude_drift_deg"]["pitch"]))
        if control:
            joints = list(lin["joint_excursion_deg"])
            items.append(("peak joint torque (N m)", measures.peak_torque(lin, joints),
                          measures.peak_torque(stf, joints)))
        rows += [{"case": key, "quantity": label, "linear": a, "stiffened": b, "change": relative_change(a, b)}
                 for label, a, b in items]
    return rows
