"""The numbers of the report's smaller tables: base rates at capture, the energy
check, the impact models, and the mode-count and bending-shape studies.

Each function returns rows of numbers (dicts); the templates format them.
``runs`` are the runs of one beam model by case key (``cases.beam_view``).
"""

from __future__ import annotations

import math

import numpy as np

from .. import pipeline
from ..plots import DEG
from . import measures, signals
from .cases import FITTED_SHAPES, MODES, fitted_key, main_keys, mode_key


def rate_rows(runs: dict) -> list[dict]:
    """Base pitch rate (deg/s, relative to the orbital frame) before and just after
    each uncontrolled impact, with the orbital rate."""
    rows = []
    pitch = 4  # the base's velocity: v_x, v_y, v_z, then w_x, w_y (pitch), w_z
    for _, _, control, key in main_keys():
        if control:
            continue
        r = runs[key]
        chaser, _ = r.scenario.pre_impact(r.result.impact)
        rows.append({"scenario": r.scenario.name, "impact": r.result.impact,
                     "before": math.degrees(np.asarray(chaser.v)[pitch]),
                     "after": math.degrees(np.asarray(r.result.v)[0, pitch]),
                     "orbital": math.degrees(r.scenario.chaser.orbit.rate)})
    return rows


def energy_rows(runs: dict) -> list[dict]:
    """The energy check (``signals.energy_check`` of the Jacobi integral) of
    scenario 1's hard impact without and with damping."""
    variants = (("no damping", "scenario1_hard_undamped"), ("2 % damping", "scenario1_hard_uncontrolled"))
    return [{"label": label, **signals.energy_check(measures.history(runs[key], "jacobi"))} for label, key in variants]


def impact_rows(runs: dict) -> list[dict]:
    """Chaser velocities before and after scenario 1's hard impact, rigid and
    flexible (angular rates in deg/s), then the kinetic energies (no "before"
    value: the energy before is the rigid and the flexible impact's own)."""
    s1, rigid = runs["scenario1_hard_uncontrolled"], runs["scenario1_hard_rigid_impact"]
    chaser, _ = s1.scenario.pre_impact("hard")
    before = np.asarray(chaser.v)
    flex = np.asarray(s1.result.impact_result.v_chaser)
    rig = np.asarray(rigid.result.impact_result.v_chaser)
    rows = []
    for name, b, r, f in zip(measures.velocity_names(s1.scenario.chaser), before, rig, flex):
        if max(abs(b), abs(r), abs(f)) < 1e-12:
            continue  # out-of-plane coordinates of the planar case
        unit = "deg/s" if ("joint" in name or " w_" in name) else "m/s"
        scale = DEG if unit == "deg/s" else 1.0
        rows.append({"name": name, "unit": unit, "before": b * scale, "rigid": r * scale, "flexible": f * scale})
    for label, key in (("kinetic energy before", "kinetic_before"), ("kinetic energy after", "kinetic_after")):
        rows.append({"name": label, "unit": "J", "before": None, "rigid": getattr(rigid.result.impact_result, key),
                     "flexible": getattr(s1.result.impact_result, key)})
    return rows


def mode_rows(runs: dict, scenario: str) -> list[dict]:
    """Per mode count: peak moments (by force summation over the span, and the
    modal EI w''(0) at the root) and tip deflections, link 1's tip period, the
    first straight-arm passage, the pitch drift, the energy dissipated, the run time."""
    rows = []
    for n in MODES:
        r = runs[mode_key(scenario, n)]
        s = pipeline.summary(r)
        rows.append({"modes": n, "moment": s["peak_span_moment_Nm"], "modal": s["peak_modal_root_moment_Nm"],
                     "tip": s["peak_tip_deflection_m"],
                     "period": measures.tip_period(r), "crossing": measures.first_straight(r),
                     "pitch": s["attitude_drift_deg"]["pitch"], "dissipated": s["energy_J"]["dissipated"],
                     "elapsed": r.elapsed})
    return rows


def shape_rows(runs: dict, scenario: str) -> list[dict]:
    """Per function count, the clamped-free modes (cf, up to the mode study's
    count) beside the fitted shapes (fit): each family's peak tip deflections and
    span moments (force summation) by link, and its run time; empty and None
    where the family was not run with that count."""
    rows = []
    for n in FITTED_SHAPES:
        row = {"functions": n}
        for family, key in (("cf", mode_key(scenario, n) if n in MODES else None), ("fit", fitted_key(scenario, n))):
            r = runs[key] if key is not None else None
            s = pipeline.summary(r) if r is not None else {}
            row[family] = {"tip": s.get("peak_tip_deflection_m", {}), "moment": s.get("peak_span_moment_Nm", {}),
                           "elapsed": r.elapsed if r is not None else None}
        rows.append(row)
    return rows
