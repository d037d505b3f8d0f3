"""The numbers of the report's comparison with the paper, one beam model at a time.

``comparison(runs)`` returns, for each of the paper's statements (the keys of
``paper.toml``), a dict of the quantities the report states beside it and the
physics that explains the difference; ``templates/comparison.md.j2`` writes the
table from them. ``runs`` are the runs of one beam model by the keys of
``cases`` (``cases.beam_view``).
"""

from __future__ import annotations

import math
import tomllib

import numpy as np

from .. import pipeline
from ..plots import DEG
from . import beam_theory, measures, second_order, signals
from .agreement import spread
from .cases import CONVERGED_SHAPES, MODES, fitted_key, mode_key, run_key
from .measures import history
from .paper import statements

JUMP_WINDOW = 10.0  # s before and after the first straight-arm passage, where the jump is measured


def comparison(runs: dict, reconstruction: dict | None = None) -> dict:
    """The quantities beside each of the paper's statements, by statement key.
    With ``reconstruction`` (``reconstruction.reconstruction_values`` of this beam
    model) scenario 3's statements also get their spread over the campaign."""
    paper = statements()
    s1h, s1s = runs[run_key("scenario1", "hard", False)], runs[run_key("scenario1", "soft", False)]
    out = {}
    for link in ("link1", "link2"):
        key = f"scenario1_root_moment_{link}"
        out[key] = scenario1_root_moment(runs, link, paper[key].value)
    out["scenario1_straight_arm"] = {"hard": measures.first_straight(s1h), "soft": measures.first_straight(s1s)}
    out["scenario1_singular_jump"] = singular_jump(s1h)
    out["scenario2_theta5_growth"] = theta5_growth(runs[run_key("scenario2", "hard", False)])
    out["scenario2_settling"] = settling(runs[run_key("scenario2", "hard", True)])
    out["scenario2_peak_torque"] = controlled_torques(runs, "scenario2")
    out["scenario3_pitch"] = scenario3_pitch(runs, paper["scenario3_pitch"])
    out["scenario3_root_moment"] = scenario3_root_moment(runs, paper["scenario3_root_moment"].value)
    out["scenario3_torques"] = controlled_torques(runs, "scenario3")
    out["scenario1_soft_oscillation"] = soft_oscillation(s1h, s1s)
    out["scenario1_impact_models"] = impact_models(s1h, runs["scenario1_hard_rigid_impact"])
    out["reconstruction"] = None if reconstruction is None else {
        name: spread(reconstruction[name]) for name in ("pitch", "peak", "calm")}
    return out


def scenario1_root_moment(runs: dict, link: str, paper_moment: float) -> dict:
    """Scenario 1's peak bending moment of ``link`` by force summation (over its
    span, where it acts, and at its root), and its modal root moment EI w''(0)
    against the most the captured system's energy allows a one-mode beam
    (``beam_theory.moment_bound``)."""
    hard, soft = runs[run_key("scenario1", "hard", False)], runs[run_key("scenario1", "soft", False)]
    b = measures.body(hard.model, link).beam
    budget = signals.energy_budget(history(hard, "jacobi"), history(hard, "gravitational"))
    s_hard, s_soft = pipeline.summary(hard), pipeline.summary(soft)
    ours = s_hard["peak_modal_root_moment_Nm"][link]
    bound = beam_theory.moment_bound(budget, b.length, b.ei_z)
    most_modes = MODES[-1]
    most = pipeline.summary(runs[mode_key("scenario1", most_modes)])
    return {"link": link, "length": b.length, "ei": b.ei_z, "hard": s_hard["peak_span_moment_Nm"][link],
            "soft": s_soft["peak_span_moment_Nm"][link], "station": s_hard["peak_span_station_m"][link],
            "root": s_hard["peak_root_moment_Nm"][link], "modal_hard": ours,
            "modal_soft": s_soft["peak_modal_root_moment_Nm"][link], "budget": budget, "bound": bound,
            "paper_energy": beam_theory.elastic_energy_of_moment(paper_moment, b.length, b.ei_z),
            "kinetic_before": hard.result.impact_result.kinetic_before, "share_of_bound": ours / bound,
            "most_modes": most_modes, "fall_with_modes": ours / most["peak_modal_root_moment_Nm"][link],
            "span_with_most_modes": most["peak_span_moment_Nm"][link], **converged(runs, "scenario1", link)}


def converged(runs: dict, scenario: str, link: str | None = None) -> dict:
    """The hard capture's peak span moment (of ``link``, or the largest of any
    beam) converged: in CONVERGED_SHAPES fitted shapes per beam, the default basis,
    stiffened beams ({"converged": None} in a beam model without those runs)."""
    key = fitted_key(scenario, CONVERGED_SHAPES)
    if key not in runs:
        return {"converged": None}
    moments = pipeline.summary(runs[key])["peak_span_moment_Nm"]
    return {"converged": moments[link] if link is not None else max(moments.values()),
            "converged_shapes": CONVERGED_SHAPES}


def singular_jump(run_) -> dict | None:
    """Peak link-2 tip deflection and mean pitch rate in the ``JUMP_WINDOW``
    seconds before and after the first straight-arm passage (None without one)."""
    tc = measures.first_straight(run_)
    if tc is None:
        return None
    t = history(run_, "time")
    before = signals.window(t, max(0.0, tc - JUMP_WINDOW), tc)
    after = signals.window(t, tc, min(t[-1], tc + JUMP_WINDOW))
    pitch_rate = np.gradient(history(run_, "pitch"), t) * DEG
    tip = np.abs(history(run_, "tip_z_link2"))
    return {"window": JUMP_WINDOW, "tip_before": tip[before].max(), "tip_after": tip[after].max(),
            "pitch_rate_before": pitch_rate[before].mean(), "pitch_rate_after": pitch_rate[after].mean()}


def theta5_growth(run_) -> dict:
    """|theta5 - theta5(0)| (deg) at the first straight-arm passage (None without
    one) and at the end, its maximum, and the passage and end times."""
    t = history(run_, "time")
    th5 = np.abs(history(run_, "theta_appendage") - history(run_, "theta_appendage")[0]) * DEG
    tc = measures.first_straight(run_)
    return {"crossing": tc, "at_crossing": None if tc is None else float(np.interp(tc, t, th5)),
            "end": th5[-1], "t_end": t[-1], "max": th5.max()}


def settling(run_) -> dict:
    """When the controlled joints settle, against the closed loop the gains of
    the run's scenario file make (``second_order``)."""
    errors = measures.joint_errors(run_)
    gains = tomllib.loads(run_.scenario.text)["control"]
    omega, zeta = gains["frequency"], gains["damping"]
    theory = second_order.step_settling_time(omega, zeta)
    return {"fraction": signals.SETTLE_FRACTION,
            "settle": max(signals.settling_time(history(run_, "time"), e) for e in errors),
            "peak_error": max(np.abs(e).max() for e in errors) * DEG,
            "omega": omega, "zeta": zeta, "theory": theory, "theory_factor": theory * omega}


def controlled_torques(runs: dict, scenario: str) -> dict:
    """Peak joint and base-pitch torques of the controlled hard and soft runs,
    their joint rates just after capture, and the persisting bending period."""
    hard, soft = runs[run_key(scenario, "hard", True)], runs[run_key(scenario, "soft", True)]
    s_hard, s_soft = pipeline.summary(hard), pipeline.summary(soft)
    return {"hard": measures.peak_torque(s_hard), "soft": measures.peak_torque(s_soft),
            "base_hard": s_hard["peak_torque_Nm"]["base_y"], "base_soft": s_soft["peak_torque_Nm"]["base_y"],
            "rate_hard": measures.initial_joint_rate(hard), "rate_soft": measures.initial_joint_rate(soft),
            "bending_period": measures.bending_period(hard), **payload_of(hard)}


def payload_of(run_) -> dict:
    """The payload's mass (t) and pitch inertia (kg m^2), and its spin (rad/s), of a run's scenario."""
    sc = run_.scenario
    rigid = sc.payload.bodies[0].rigid
    return {"payload_t": rigid.mass / 1000.0, "payload_inertia": float(np.asarray(rigid.inertia)[1, 1]),
            "spin": float(np.linalg.norm(sc.payload_spin))}


def scenario3_pitch(runs: dict, paper) -> dict:
    """Scenario 3's station pitch at the end against the momentum the shuttle's
    spin carries, and when the drift sets in (the first straight-arm passage)."""
    hard, soft = runs[run_key("scenario3", "hard", False)], runs[run_key("scenario3", "soft", False)]
    t = history(hard, "time")
    end = float(t[-1])
    pitch = history(hard, "pitch")
    pitch_end = float(pitch[-1] - pitch[0])
    p = payload_of(hard)
    i_station = float(np.asarray(hard.scenario.chaser.bodies[0].rigid.inertia)[1, 1])
    spin_momentum = p["payload_inertia"] * p["spin"]
    out = {"t_end": end, "hard": math.degrees(pitch_end),
           "soft": math.degrees(history(soft, "pitch")[-1] - history(soft, "pitch")[0]),
           "spin_momentum": spin_momentum,
           "paper_share": i_station * math.radians(paper.value) / paper.at_s / spin_momentum,
           "share": i_station * abs(pitch_end) / end / spin_momentum, "crossing": measures.first_straight(hard)}
    tc = out["crossing"]
    if tc is not None:
        pitch_deg = np.degrees(pitch - pitch[0])
        out.update(before_max=np.abs(pitch_deg[signals.window(t, 0.0, tc)]).max(),
                   elbow_at_capture=math.degrees(history(hard, "theta_link2")[0]),
                   rate_after=(pitch_deg[-1] - np.interp(tc, t, pitch_deg)) / (end - tc))
    return out


def scenario3_root_moment(runs: dict, paper_moment: float) -> dict:
    """Scenario 3's peak root moments at and away from the straight-arm passages,
    the boom's stiffness against the SRMS's, and the energy a moment takes."""
    hard, soft = runs[run_key("scenario3", "hard", False)], runs[run_key("scenario3", "soft", False)]
    boom = measures.body(hard.model, "link1").beam
    srms = measures.body(runs[run_key("scenario1", "hard", False)].model, "link1").beam
    p = payload_of(hard)
    return {"hard": measures.peak_span_moment(hard), "soft": measures.peak_span_moment(soft),
            "modal_hard": measures.peak_modal_root_moment(hard),
            "calm": measures.peak_moment_away_from_singular(hard), "payload_t": p["payload_t"],
            "stiffness_ratio": boom.ei_z / srms.ei_z, "ei": boom.ei_z,
            "paper_energy": beam_theory.elastic_energy_of_moment(paper_moment, boom.length, boom.ei_z),
            "elastic_peak": float(np.max(history(hard, "elastic"))),
            "spin_energy": 0.5 * p["payload_inertia"] * p["spin"] ** 2, **converged(runs, "scenario3")}


def soft_oscillation(hard, soft) -> dict:
    """Peak tip deflections of scenario 1's hard and soft captures and the soft contact impulse."""
    return {"hard": max(pipeline.summary(hard)["peak_tip_deflection_m"].values()),
            "soft": max(pipeline.summary(soft)["peak_tip_deflection_m"].values()),
            "impulse": np.linalg.norm(soft.result.impact_result.impulse_force)}


def impact_models(flexible, rigid) -> dict:
    """How far apart the chaser's velocities after the rigid and the flexible
    impact are: relative change of the rigid coordinates, largest modal rates."""
    v_r, v_f = np.asarray(rigid.result.impact_result.v_chaser), np.asarray(flexible.result.impact_result.v_chaser)
    modal = measures.modal_indices(flexible.scenario.chaser)
    rigid_idx = [i for i in range(v_f.size) if i not in modal]
    return {"change": np.linalg.norm(v_r[rigid_idx] - v_f[rigid_idx]) / np.linalg.norm(v_f[rigid_idx]),
            "modal_flexible": np.abs(v_f[modal]).max(), "modal_rigid": np.abs(v_r[modal]).max()}
