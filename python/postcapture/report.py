"""``postcapture reproduce``: every case of the paper, its figures and a report.

The cases (scenario x impact x control, plus the rigid-impact, undamped and
mode-count variants) are run by ``pipeline.run`` twice: with the paper's linear
beams, which reproduce the paper, and with geometric stiffening (the default
beam model), whose differences the report shows figure by figure. Every number
in the report is computed from those runs (or from the scenario data) when the
report is written.
"""

from __future__ import annotations

import math
import shutil
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from . import _core, animation, campaign, pipeline, plots
from .document import Document
from .files import save_figure, write_atomically
from .plots import DEG, HARD, SOFT, Case
from .campaign.metrics import PASSAGE_MARGIN, calm_root_moment
from .scenario import every_beam, load_scenario

MODES = (1, 2, 3, 4)
QUICK_T_END = 3.0     # s, every case in --quick
GIF_FRAMES = 120      # animation frames (--quick: a quarter)
SETTLE_FRACTION = 0.02  # settling: error within 2 % of its peak
# Output rate of the mode-count runs: the 4th bending mode of an SRMS boom is at
# 5.5 Hz, so the files' 10 Hz would undersample its peaks.
MODE_OUTPUT_RATE = 50.0
PERIOD_WINDOW = 20.0  # s, where the impact-excited vibration is measured


@dataclass
class Spec:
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


STIFFENED = "_stiffened"  # key suffix of the runs with geometric stiffening
# The paper's symbols of the plotted angles (pitch of the mother spacecraft, then
# the joints from the shoulder; theta5 is scenario 2's appendage hinge).
PAPER_SYMBOLS = {"pitch": "θ1", "link1": "θ2", "link2": "θ3", "end_effector": "θ4", "appendage": "θ5"}


def cases() -> list[Spec]:
    """Every case the report needs."""
    out = []
    for name, controls in (("scenario1", (False,)), ("scenario2", (False, True)), ("scenario3", (False, True))):
        for control in controls:
            for impact in ("hard", "soft"):
                out.append(Spec(f"{name}_{impact}_{'controlled' if control else 'uncontrolled'}", name, impact, control))
    out.append(Spec("scenario1_hard_rigid_impact", "scenario1", "hard", impact_model="rigid"))
    out.append(Spec("scenario1_hard_undamped", "scenario1", "hard", damping=0.0))
    for name in ("scenario1", "scenario3"):
        for n in MODES[1:]:
            out.append(Spec(f"{name}_hard_modes{n}", name, "hard", modes=n, output_rate=MODE_OUTPUT_RATE))
    # The mode study again in the tip-load shapes, with stiffened beams only (the package's default).
    tip_load = [Spec(tip_load_key(name, n) + STIFFENED, name, "hard", modes=n, output_rate=MODE_OUTPUT_RATE,
                     geometric_stiffening=True, bending_shapes="tip-load")
                for name in ("scenario1", "scenario3") for n in MODES]
    return out + [replace(spec, key=spec.key + STIFFENED, geometric_stiffening=True) for spec in out] + tip_load


def beam_view(runs, stiffened: bool) -> dict:
    """The runs of one beam model, by the keys of the paper's (linear) cases."""
    if not stiffened:
        return {k: r for k, r in runs.items() if not k.endswith(STIFFENED)}
    return {k[:-len(STIFFENED)]: r for k, r in runs.items() if k.endswith(STIFFENED)}


def run_cases(specs, out_dir: Path, t_end=None, progress=True) -> dict:
    """Run and save (CSV, NPZ, JSON in ``out_dir``) every case; returns runs by key."""
    runs = {}
    for k, spec in enumerate(specs, 1):
        if progress:
            sys.stderr.write(f"[{k}/{len(specs)}] {spec.key}\n")
        scenario = load_scenario(spec.scenario, spec.overrides())
        runs[spec.key] = pipeline.run(scenario, impact=spec.impact, impact_model=spec.impact_model,
                                      control=spec.control, t_end=t_end, output_rate=spec.output_rate,
                                      geometric_stiffening=spec.geometric_stiffening,
                                      progress=spec.key if progress else False)
        pipeline.save(runs[spec.key], out_dir, spec.key)
    return runs


# ------------------------------------------------------------ physics checks

def clamped_free_mode(length: float, points: int = 96):
    """First clamped-free bending mode with unit tip value, computed here
    independently of the core: returns (phi''(0), integral of phi''^2 dx)."""
    beta = 1.8751040687119611 / length
    sigma = (math.cosh(beta * length) + math.cos(beta * length)) / (math.sinh(beta * length) + math.sin(beta * length))

    def shape(x):
        return np.cosh(beta * x) - np.cos(beta * x) - sigma * (np.sinh(beta * x) - np.sin(beta * x))

    def curvature(x):
        return beta ** 2 * (np.cosh(beta * x) + np.cos(beta * x) - sigma * (np.sinh(beta * x) + np.sin(beta * x)))

    tip = shape(length)
    nodes, weights = np.polynomial.legendre.leggauss(points)
    x = 0.5 * length * (nodes + 1.0)
    integral = 0.5 * length * np.sum(weights * (curvature(x) / tip) ** 2)
    return curvature(0.0) / tip, integral


def elastic_energy_of_moment(moment: float, length: float, ei: float) -> float:
    """Elastic energy (J) a one-mode beam stores when its root moment is ``moment``:
    U = M^2 int(phi''^2) / (2 EI phi''(0)^2)."""
    c0, integral = clamped_free_mode(length)
    return moment ** 2 * integral / (2.0 * ei * c0 ** 2)


def moment_bound(energy: float, length: float, ei: float) -> float:
    """Largest root moment (N m) a one-mode beam can reach with elastic energy ``energy``."""
    return math.sqrt(max(energy, 0.0) / elastic_energy_of_moment(1.0, length, ei))


def body(model, name):
    """The body called ``name`` (or ``payload.<name>``) of a model."""
    for b in model.bodies:
        if b.name in (name, f"payload.{name}"):
            return b
    raise KeyError(name)


def history(run_, name):
    """One time history of a run as a numpy array: a variable of its Dataset
    (``Run.dataset``), or its output times for ``"time"``."""
    return run_.dataset[name].values


def energy_budget(run_) -> float:
    """Upper bound of the elastic energy along an uncontrolled run: U = J - T - G
    <= J(0) - G(t), since damping only removes energy and T >= 0."""
    return float(np.max(history(run_, "jacobi")[0] - history(run_, "gravitational")))


def settling_time(t, error, fraction=SETTLE_FRACTION) -> float:
    """Last time |error| exceeds ``fraction`` of its peak (0 if never)."""
    e = np.abs(np.asarray(error))
    above = np.nonzero(e > fraction * e.max())[0]
    return float(t[above[-1]]) if above.size else 0.0


def window(run_, t0, t1):
    """Boolean mask of output times in [t0, t1]."""
    t = history(run_, "time")
    return (t >= t0) & (t <= t1)


def first_straight(run_):
    """Time of the first passage through the straight (singular) arm, or None."""
    s = pipeline.singular_crossings(run_)
    times = [t for t, k in zip(s["times_s"], s["kinds"]) if k == "straight"]
    return times[0] if times else None


def g(x, digits=3) -> str:
    """A number for the report (``digits`` significant figures; n/a for None)."""
    if x is None:
        return "n/a"
    return f"{x:.{digits}g}"


# ------------------------------------------------------------ figures

# The paper's figures: (scenario, controlled). Each also gets a companion figure
# of its hard-impact run with the linear beams against geometric stiffening.
PAPER_FIGURES = {"fig3_scenario1": ("scenario1", False), "fig4_scenario2": ("scenario2", False),
                 "fig5_scenario2_controlled": ("scenario2", True), "fig6_scenario2_torques": ("scenario2", True),
                 "fig7_scenario3": ("scenario3", False), "fig8_scenario3_controlled": ("scenario3", True)}
LINEAR_STYLE = {"color": "tab:red", "linestyle": "--", "linewidth": 1.0}


def run_key(scenario, impact, control) -> str:
    """Key of a main case, e.g. ``scenario1_hard_uncontrolled``."""
    return f"{scenario}_{impact}_{'controlled' if control else 'uncontrolled'}"


def figures(all_runs, fig_dir: Path, gif_frames: int = GIF_FRAMES) -> dict:
    """Every figure of the report; returns paths by name (None when not made)."""
    fig_dir.mkdir(parents=True, exist_ok=True)
    runs = beam_view(all_runs, False)
    d = {k: r.dataset for k, r in runs.items()}
    d_stiff = {k: r.dataset for k, r in beam_view(all_runs, True).items()}

    def pair(scenario, control):
        suffix = "controlled" if control else "uncontrolled"
        return [Case("hard impact", d[f"{scenario}_hard_{suffix}"], HARD),
                Case("soft impact", d[f"{scenario}_soft_{suffix}"], SOFT)]

    arm, links = ["link1", "link2", "end_effector"], ["link1", "link2"]
    angles, tips, torques = (plots.angle_panels(names=arm, symbols=PAPER_SYMBOLS), plots.tip_panels(names=links),
                             plots.torque_panels(names=arm))
    theta5 = plots.angle_panels(names=["appendage"], symbols=PAPER_SYMBOLS)[1]
    # Scenario 3's straight-arm passages spike to 1e5 N m for a fraction of a second.
    moments = plots.moment_panels(names=links, clip=0.95)
    specs = {
        "fig3_scenario1": (pair("scenario1", False), angles + tips,
                           "Scenario 1, uncontrolled: joint rotations and tip deflections"),
        "fig4_scenario2": (pair("scenario2", False), [theta5] + plots.tip_panels(names=links + ["appendage"]),
                 "Scenario 2, uncontrolled: theta5 and tip deflections"),
        "fig5_scenario2_controlled": (pair("scenario2", True), angles + [theta5], "Scenario 2, controlled: joint rotations"),
        "fig6_scenario2_torques": (pair("scenario2", True), torques, "Scenario 2, controlled: control torques"),
        "fig7_scenario3": (pair("scenario3", False), angles + moments,
                           "Scenario 3, uncontrolled: station pitch, joints, root moments"),
        "fig8_scenario3_controlled": (pair("scenario3", True), angles + torques, "Scenario 3, controlled: joints and torques"),
        "energy_scenario1": ([Case("2 % damping", d["scenario1_hard_uncontrolled"], HARD),
                    Case("no damping", d["scenario1_hard_undamped"], {"color": "tab:red", "linestyle": "-.", "linewidth": 0.6})],
                   plots.energy_panels(envelope=1.0), "Scenario 1, hard impact: energy check"),
        "impact_model_scenario1": ([Case("flexible impact", d["scenario1_hard_uncontrolled"], HARD),
                          Case("rigid impact", d["scenario1_hard_rigid_impact"], {"color": "tab:green", "linestyle": ":"})],
                         angles + tips, "Scenario 1, hard impact: rigid versus flexible impact model"),
    }
    out = {key: save_figure(plots.history_figure(c, p, title), fig_dir / f"{key}.png")
           for key, (c, p, title) in specs.items()}
    for key, (scenario, control) in PAPER_FIGURES.items():
        k = run_key(scenario, "hard", control)
        compare = [Case("linear beams (paper)", d[k], LINEAR_STYLE), Case("geometric stiffening", d_stiff[k], HARD)]
        _, panels, title = specs[key]
        # The case only ("Scenario 1, uncontrolled"): the full title would run under the legend.
        out[key + STIFFENED] = save_figure(
            plots.history_figure(compare, panels, f"{title.split(':')[0]}, hard impact: linear vs stiffened beams"),
            fig_dir / f"{key}{STIFFENED}.png")
    # Curves that nearly coincide stay apart by line style and width as well as colour.
    styles = [{"color": "k", "linewidth": 2.4, "linestyle": "-", "alpha": 0.5},
              {"color": "tab:blue", "linewidth": 1.4, "linestyle": "--"},
              {"color": "tab:orange", "linewidth": 1.2, "linestyle": "-."},
              {"color": "tab:green", "linewidth": 1.0, "linestyle": ":"}]
    for name in ("scenario1", "scenario3"):
        mode_cases = [Case(f"{n} mode{'s' if n > 1 else ''}", d[mode_key(name, n)], styles[n - 1]) for n in MODES]
        panels = (plots.angle_panels(names=["link2"], symbols=PAPER_SYMBOLS) + plots.tip_panels(names=["link1", "link2"])
                  + plots.moment_panels(names=["link1", "link2"], clip=0.95 if name == "scenario3" else None))
        out[f"modes_{name}"] = save_figure(
            plots.history_figure(mode_cases, panels, f"{name.capitalize()}, hard impact: modes per beam 1 to 4"),
            fig_dir / f"modes_{name}.png")
    base = runs["scenario1_hard_uncontrolled"]
    motion = (base.model, history(base, "time"), base.result.q)
    out["snapshots_scenario1"] = save_figure(
        animation.snapshot_figure(*motion, "Scenario 1, hard impact: configurations (orbital x-z plane)"),
        fig_dir / "snapshots_scenario1.png")
    out["scenario1_hard_gif"] = None  # matplotlib writes GIFs with pillow only
    if animation.pillow_available():
        gif = animation.animate(*motion, "Scenario 1, hard impact", max_frames=gif_frames)
        out["scenario1_hard_gif"] = animation.write_gif(gif, fig_dir / "scenario1_hard.gif")
    return out


def mode_key(scenario, n):
    """Run key of the hard-impact run of ``scenario`` with ``n`` modes per beam."""
    return f"{scenario}_hard_uncontrolled" if n == 1 else f"{scenario}_hard_modes{n}"


def tip_load_key(scenario, n):
    """Run key of the hard-impact run of ``scenario`` with ``n`` tip-load shapes per beam."""
    return f"{scenario}_hard_tip_load{n}"


# ------------------------------------------------------------ report sections

def comparison_rows(runs, reconstruction=None) -> list[list[str]]:
    """The table of the paper's stated results beside ours, with the physics of each
    difference; with ``reconstruction`` (values of the scenario-3 reconstruction
    campaign) scenario 3's statements are also given as the band over it."""
    rows = []
    recon = {} if reconstruction is None else {
        "pitch": f"; over the reconstructions: {band(reconstruction['pitch'])} deg",
        "moment": f"; over the reconstructions: {band(reconstruction['peak'])} N m, away from the passages "
                  f"{band(reconstruction['calm'])} N m"}
    s1h, s1s = runs["scenario1_hard_uncontrolled"], runs["scenario1_soft_uncontrolled"]
    sum1h, sum1s = pipeline.summary(s1h), pipeline.summary(s1s)
    budget = energy_budget(s1h)
    for link, paper in (("link1", 230.0), ("link2", 32.0)):
        b = body(s1h.model, link)
        L, ei = b.beam.length, b.beam.ei_z
        ours = sum1h["peak_root_moment_Nm"][link]
        bound = moment_bound(budget, L, ei)
        need = elastic_energy_of_moment(paper, L, ei)
        if link == "link1":
            why = (f"Energy bound. With one mode the root moment fixes the elastic energy, "
                   f"U = M^2 int(phi''^2)/(2 EI phi''(0)^2): {paper:g} N m in {link} (EI = {ei:g} N m^2, l = {L:g} m) "
                   f"stores {g(need)} J, but the whole captured system holds only {g(budget)} J (max of J(0) - G(t); "
                   f"kinetic energy before impact {g(s1h.result.impact_result.kinetic_before)} J, fixed by the stated "
                   f"speeds and Table 1 masses, not by the reconstructed geometry), so no motion of this model exceeds "
                   f"{g(bound)} N m. Ours reaches {ours / bound:.0%} of that bound. The paper's value cannot be reached "
                   f"with its stated speeds and Table 1 data.")
        else:
            why = (f"Same energy bound ({g(bound)} N m): {paper:g} N m would store {g(need)} J against the {g(budget)} J "
                   f"available; ours reaches {ours / bound:.0%} of the bound. The mode-count table shows our one-mode peak "
                   f"moments fall by a factor {g(ours / mode_peak(runs, 'scenario1', link, MODES[-1]), 2)} with "
                   f"{MODES[-1]} modes, while "
                   f"the tip deflections converge: root curvature converges slower than displacement.")
        why += (" Moreover the joints are unactuated here: the exact bending moment at a torque-free hinge is the "
                "hinge torque, zero. Clamped-free modes force a nonzero root curvature there, which decays towards zero "
                "as modes are added (tests/python/test_beam_loads.py checks this on a hinged beam), so EI w''(0) of a "
                "one-mode model over-states the load at a free joint.")
        rows.append([f"Scenario 1 hard: max root bending moment, {link}", f"{paper:g} N m",
                     f"{g(ours)} N m (soft: {g(sum1s['peak_root_moment_Nm'][link])} N m)", why])
    tc = first_straight(s1h)
    tc_soft = first_straight(s1s)
    rows.append(["Scenario 1 hard: theta3 through zero (straight arm)", "about 45 s",
                 f"{g(tc)} s (soft: {g(tc_soft)} s)",
                 "Not a prediction: the initial elbow angle is not given in the paper and was chosen in scenario1.toml "
                 "(74 deg) so that the hard-impact arm straightens near 45 s. It checks the reconstruction, and the "
                 "mode-count table below shows how the crossing time moves with the number of modes."])
    if tc is not None:
        t_end = history(s1h, "time")[-1]
        before, after = window(s1h, max(0.0, tc - 10.0), tc), window(s1h, tc, min(t_end, tc + 10.0))
        pitch_rate = np.gradient(history(s1h, "pitch"), history(s1h, "time")) * DEG
        tip = np.abs(history(s1h, "tip_z_link2"))
        rows.append(["Scenario 1 hard: jump in deflections and attitude drift at the singular configuration",
                     "jump in deflections, significant drift of theta1",
                     f"peak link-2 tip deflection {g(tip[before].max())} m in the 10 s before, {g(tip[after].max())} m after; "
                     f"mean pitch rate {g(pitch_rate[before].mean())} deg/s before, {g(pitch_rate[after].mean())} deg/s after",
                     "At theta3 = 0 the arm's Jacobian loses rank: motion of the payload along the arm can no longer be taken "
                     "up by joint rotation, so the free joints' momentum exchange with the base and the links' bending change "
                     "course there. The size of the jump depends on the reconstructed geometry."])
    s2h = runs["scenario2_hard_uncontrolled"]
    tc2 = first_straight(s2h)
    th5 = np.abs(history(s2h, "theta_appendage") - history(s2h, "theta_appendage")[0]) * DEG
    if tc2 is not None:
        at = float(np.interp(tc2, history(s2h, "time"), th5))
        ours = f"|theta5 - theta5(0)| = {g(at)} deg at the crossing ({g(tc2)} s), {g(th5[-1])} deg at {g(history(s2h, 'time')[-1])} s"
    else:
        ours = f"no straight-arm crossing in this horizon; |theta5 - theta5(0)| reaches {g(th5.max())} deg"
    rows.append(["Scenario 2 hard: theta5 grows after the singular configuration", "tendency to grow after 45 s", ours,
                 "The appendage hinge is passive (no stiffness, no motor): theta5 has no restoring torque, so any "
                 "angular momentum passed to the appendage makes it drift. The hinge's placement is reconstructed."])
    s2c, s2cs = runs["scenario2_hard_controlled"], runs["scenario2_soft_controlled"]
    joints = ["link1", "link2", "end_effector"]
    errors = [history(s2c, f"theta_{j}") - history(s2c, f"theta_{j}")[0] for j in joints]
    settle = max(settling_time(history(s2c, "time"), e) for e in errors)
    peak_err = max(np.abs(e).max() for e in errors) * DEG
    rows.append(["Scenario 2 controlled: joints back to their initial values", "within 20 s",
                 f"within {SETTLE_FRACTION:.0%} of their peak error ({g(peak_err)} deg) after {g(settle)} s",
                 "Eq. 32 makes each controlled coordinate a second-order system with the chosen gains (omega = 0.5 rad/s, "
                 "zeta = 1, scenario2.toml: the paper gives none), whose 2 % settling time is 5.8/omega = 11.7 s; the "
                 "uncontrolled elastic coordinates enter through c-hat and add the residual oscillation."])
    sum2c, sum2cs = pipeline.summary(s2c), pipeline.summary(s2cs)
    pj = max(sum2c["peak_torque_Nm"][j] for j in joints)
    pjs = max(sum2cs["peak_torque_Nm"][j] for j in joints)
    rows.append(["Scenario 2 controlled: peak control torque (hard impact)", "about 40 N m",
                 f"joints {g(pj)} N m (soft {g(pjs)} N m); base pitch {g(sum2c['peak_torque_Nm']['base_y'])} N m",
                 "The torque -M-hat (D1 theta-dot + D2 e) - c-hat is largest just after capture, where it cancels the "
                 f"post-impact joint rates (norm {g(initial_joint_rate(s2c))} deg/s hard, {g(initial_joint_rate(s2cs))} "
                 "deg/s soft, set by the impact and the reconstructed approach); it scales linearly with D1 = 2 zeta omega, "
                 "and the paper's gains are unknown, so the order of magnitude is what can be compared. "
                 + hard_versus_soft(pj, pjs)])
    s3h, s3s = runs["scenario3_hard_uncontrolled"], runs["scenario3_soft_uncontrolled"]
    sc = s3h.scenario
    i_station = float(np.asarray(sc.chaser.bodies[0].rigid.inertia)[1, 1])
    i_shuttle = float(np.asarray(sc.payload.bodies[0].rigid.inertia)[1, 1])
    spin = float(np.linalg.norm(sc.payload_spin))
    h_spin = i_shuttle * spin
    T = float(history(s3h, "time")[-1])
    pitch_T = float(history(s3h, "pitch")[-1] - history(s3h, "pitch")[0])
    paper_pitch = math.radians(6.6)
    tc3 = first_straight(s3h)
    if tc3 is not None:
        before = window(s3h, 0.0, tc3)
        pitch_deg = np.degrees(history(s3h, "pitch") - history(s3h, "pitch")[0])
        after_rate = (pitch_deg[-1] - np.interp(tc3, history(s3h, "time"), pitch_deg)) / (T - tc3)
        trigger = (f" Ours stays within {g(np.abs(pitch_deg[before]).max())} deg until the arm first passes through the "
                   f"straight, singular configuration at {g(tc3)} s (elbow angle at capture "
                   f"{math.degrees(history(s3h, 'theta_link2')[0]):.0f} deg, reconstructed) and then drifts at "
                   f"{g(after_rate)} deg/s: the drift is set by when the arm reaches full extension.")
    else:
        trigger = ""
    rows.append([f"Scenario 3 uncontrolled: station pitch after {g(T)} s", "about 6.6 deg at 100 s",
                 f"{g(math.degrees(pitch_T))} deg (soft: {g(math.degrees(history(s3s, 'pitch')[-1] - history(s3s, 'pitch')[0]))} deg)"
                 + recon.get("pitch", ""),
                 f"Momentum budget: the shuttle's spin carries I omega = {g(h_spin)} N m s about its CM. A mean station "
                 f"pitch rate theta/T needs I_station theta/T: the paper's 6.6 deg in 100 s is "
                 f"{i_station * paper_pitch / 100.0 / h_spin:.1%} of the spin momentum, ours "
                 f"{i_station * abs(pitch_T) / T / h_spin:.1%}. How much is handed to the station depends on where the "
                 "grapple lies relative to the shuttle's CM and on the approach direction, both reconstructed "
                 "(scenario3.toml), and on the free joints' motion." + trigger])
    sum3h = pipeline.summary(s3h)
    m3 = max(sum3h["peak_root_moment_Nm"].values())
    b3 = body(s3h.model, "link1")
    calm = peak_moment_away_from_singular(s3h)
    calm_text = "" if calm is None else (
        f"More than {g(PASSAGE_MARGIN)} s away from the straight-arm passages our peak root moment is {g(calm)} N m "
        f"({calm / 15.0:.2g} times the paper's 15 N m), {m3 / calm:.2g} times less than at the passages. ")
    rows.append(["Scenario 3 uncontrolled: max root bending moment", "about 15 N m",
                 f"{g(m3)} N m (soft: {g(max(pipeline.summary(s3s)['peak_root_moment_Nm'].values()))} N m)"
                 + recon.get("moment", ""),
                 calm_text + "The large peaks come at the passages through the straight arm, where the arm is fully "
                 f"extended and the shuttle's ({g(sc.payload.bodies[0].rigid.mass / 1000.0)} t) motion along it is "
                 "arrested by the booms within a fraction of a second; the stiff booms (EI "
                 f"{b3.beam.ei_z / body(s1h.model, 'link1').beam.ei_z:.0f} times the SRMS's) turn small deflections into "
                 f"large moments. Energy: 15 N m in a one-mode SSRMS boom (EI = {g(b3.beam.ei_z)} N m^2) stores "
                 f"{g(elastic_energy_of_moment(15.0, b3.beam.length, b3.beam.ei_z))} J; our arm's elastic energy peaks at "
                 f"{g(float(np.max(history(s3h, 'elastic'))))} J out of the {g(0.5 * i_shuttle * spin ** 2)} J that the "
                 "shuttle's spin carries. Whether the paper's arm reached full extension within 100 s depends on the "
                 "configuration it does not give."])
    s3c, s3cs = pipeline.summary(runs["scenario3_hard_controlled"]), pipeline.summary(runs["scenario3_soft_controlled"])
    peak = lambda s: max(s["peak_torque_Nm"][j] for j in joints)  # noqa: E731
    rows.append(["Scenario 3 controlled: control torques", "order 1e5 N m, larger for the hard impact",
                 f"joints: hard {g(peak(s3c))} N m, soft {g(peak(s3cs))} N m; base pitch: hard "
                 f"{g(s3c['peak_torque_Nm']['base_y'])} N m, soft {g(s3cs['peak_torque_Nm']['base_y'])} N m",
                 f"M-hat carries the shuttle ({g(i_shuttle)} kg m^2, {g(sc.payload.bodies[0].rigid.mass / 1000.0)} t, "
                 "its CM metres from the wrist): with the chosen gains, cancelling joint rates of order the spin "
                 "(post-impact joint-rate norm "
                 f"{g(initial_joint_rate(runs['scenario3_hard_controlled']))} deg/s hard, "
                 f"{g(initial_joint_rate(runs['scenario3_soft_controlled']))} deg/s soft) takes torques of order "
                 "I omega D1 ~ 1e5 N m, as in the paper. " + hard_versus_soft(peak(s3c), peak(s3cs))
                 + oscillation_note(runs["scenario3_hard_controlled"])])
    tip_h = max(sum1h["peak_tip_deflection_m"].values())
    tip_s = max(sum1s["peak_tip_deflection_m"].values())
    rows.append(["Scenario 1: soft impact excites no elastic oscillation", "not excited",
                 f"peak tip deflection soft {g(tip_s)} m vs hard {g(tip_h)} m; contact impulse soft "
                 f"{g(np.linalg.norm(s1s.result.impact_result.impulse_force))} N s",
                 "Matched velocities: no impulse, so the modes start at rest; what remains is driven by the free "
                 "joints' centrifugal and Coriolis loads as the spinning payload swings the arm."])
    rig = runs["scenario1_hard_rigid_impact"].result.impact_result
    flex = s1h.result.impact_result
    v_r, v_f = np.asarray(rig.v_chaser), np.asarray(flex.v_chaser)
    modal = modal_indices(s1h.scenario.chaser)
    rigid_idx = [i for i in range(v_f.size) if i not in modal]
    change = np.linalg.norm(v_r[rigid_idx] - v_f[rigid_idx]) / np.linalg.norm(v_f[rigid_idx])
    rows.append(["Scenario 1 hard: rigid versus flexible impact initial conditions", "quite different",
                 f"rigid coordinates differ by {change:.0%}; "
                 f"modal rates {g(np.abs(v_f[modal]).max())} (flexible) vs {g(np.abs(v_r[modal]).max())} m/s (rigid)",
                 "In the rigid impact the modal rates pass through the impact unchanged (zero), so the rigid coordinates "
                 "alone absorb the impulse; in the flexible impact the links' tips move with the impulse too."])
    return rows


# ------------------------------------------------- scenario 3 reconstruction

PAPER_PITCH_DEG = 6.6    # scenario 3 uncontrolled, station pitch after 100 s
PAPER_MOMENT = 15.0      # N m, scenario 3 uncontrolled root bending moment
# Agreement in magnitude, as the paper's numbers are read off its figures: the
# pitch within a factor 1.5, the root moment away from the passages within 3.
PITCH_FACTOR, MOMENT_FACTOR = 1.5, 3.0


def run_reconstruction(out: Path, t_end=None, progress=True) -> dict:
    """The shipped scenario-3 reconstruction campaign with each beam model: results
    tables by "linear" and "stiffened", each with its campaign report in ``out``."""
    c = campaign.load_campaign(campaign.campaign_path("reconstruction"))
    tables = {}
    for name, stiffening in (("linear", False), ("stiffened", True)):
        run = {**c.run, "geometric_stiffening": stiffening, **({} if t_end is None else {"t_end": t_end})}
        variant = replace(c, run=run)
        folder = out / name
        shutil.rmtree(folder, ignore_errors=True)
        outcome = campaign.run_campaign(variant, folder, progress=progress)
        tables[name] = (variant, campaign.read_results(outcome.results))
        campaign.write_report(variant, tables[name][1], folder, outcome.elapsed)
    return tables


def reconstruction_values(table) -> dict:
    """Per case that ran: station pitch after the run (deg), peak and calm root
    moments (N m, every link), straight-arm passages."""
    rows = [r for r in table.to_pylist() if r["status"] == "ok"]
    peak = [max(v for k, v in r.items() if k.startswith("peak_root_moment_")) for r in rows]
    return {"rows": rows, "pitch": np.array([r["attitude_drift_pitch"] for r in rows]),
            "peak": np.array(peak), "calm": np.array([r["calm_root_moment"] for r in rows]),
            "passages": np.array([r["straight_arm_passages"] for r in rows])}


def band(x) -> str:
    """min to max (median) of the finite values."""
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    return "none" if x.size == 0 else f"{g(np.min(x))} to {g(np.max(x))} (median {g(np.median(x))}, {x.size} cases)"


def consistent(values) -> dict:
    """Which reconstructions agree with each of the paper's scenario-3 statements."""
    pitch = np.abs(values["pitch"])
    pitch_ok = (pitch >= PAPER_PITCH_DEG / PITCH_FACTOR) & (pitch <= PAPER_PITCH_DEG * PITCH_FACTOR)
    calm = values["calm"]
    moment_ok = np.isfinite(calm) & (calm >= PAPER_MOMENT / MOMENT_FACTOR) & (calm <= PAPER_MOMENT * MOMENT_FACTOR)
    return {"pitch": pitch_ok, "moment": moment_ok, "both": pitch_ok & moment_ok}


def reconstruction_section(doc, tables) -> None:
    """The section on scenario 3 over the reconstruction campaign (both beam models' tables)."""
    variant, _ = tables["linear"]
    doc.heading("Scenario 3 over the unknowns of its reconstruction")
    swept = "; ".join(f"`{p.key}`: {', '.join(str(v) for v in p.values)}" for p in variant.parameters)
    doc.paragraph("The paper does not give scenario 3's configuration at capture, the grapple side, the approach "
                  "direction, the station's initial rate (free with zero momentum, co-rotating with the orbital frame "
                  "or inertially fixed), or the altitude. Rather than one "
                  f"reconstruction, the shipped campaign `reconstruction` sweeps them ({variant.cases} hard captures, "
                  f"uncontrolled): {swept}. Each statement of the paper is compared with the band over these "
                  "reconstructions, for both beam models.")
    vals = {name: reconstruction_values(t) for name, (_, t) in tables.items()}
    ok = {name: consistent(v) for name, v in vals.items()}
    doc.table(["Quantity", "Paper", "Band, linear beams", "Band, geometric stiffening"], [
        ["Station pitch after the run (deg)", f"about {PAPER_PITCH_DEG:g}", band(vals["linear"]["pitch"]),
         band(vals["stiffened"]["pitch"])],
        ["Peak root moment, any link (N m)", f"about {PAPER_MOMENT:g}", band(vals["linear"]["peak"]),
         band(vals["stiffened"]["peak"])],
        [f"Peak root moment more than {g(PASSAGE_MARGIN)} s from the straight-arm passages (N m)",
         f"about {PAPER_MOMENT:g}", band(vals["linear"]["calm"]), band(vals["stiffened"]["calm"])],
        ["Straight-arm passages", "not stated", band(vals["linear"]["passages"]), band(vals["stiffened"]["passages"])],
        [f"Cases with |pitch| within a factor {PITCH_FACTOR:g} of {PAPER_PITCH_DEG:g} deg", "",
         str(int(ok["linear"]["pitch"].sum())), str(int(ok["stiffened"]["pitch"].sum()))],
        [f"Cases with the moment away from passages within a factor {MOMENT_FACTOR:g} of {PAPER_MOMENT:g} N m", "",
         str(int(ok["linear"]["moment"].sum())), str(int(ok["stiffened"]["moment"].sum()))],
        ["Cases consistent with both statements at once", "", str(int(ok["linear"]["both"].sum())),
         str(int(ok["stiffened"]["both"].sum()))],
    ])
    for name in ("linear", "stiffened"):
        rows = [r for r, good in zip(vals[name]["rows"], ok[name]["both"]) if good]
        if rows:
            keys = [p.key for p in variant.parameters]
            doc.paragraph(f"Reconstructions consistent with both statements ({name} beams), first ten:")
            doc.table(["case", *keys, "pitch (deg)", "moment away from passages (N m)"],
                      [[str(r["case"]), *[str(r[k]) for k in keys], g(r["attitude_drift_pitch"]),
                        g(r["calm_root_moment"])] for r in rows[:10]])
        else:
            doc.paragraph(f"No reconstruction is consistent with both statements at once with {name} beams: where the "
                          "pitch agrees, the booms' moments away from the passages are larger than the paper's.")
    doc.paragraph("The campaign reports (`reconstruction/linear/report.html`, `reconstruction/stiffened/report.html`) "
                  "show each metric against each unknown; `postcapture campaign reconstruction --case N` re-runs a case.")


def tip_period(run_, window_s=None):
    """Mean oscillation period of link 1's tip deflection in the first seconds
    (twice the mean spacing of its zero crossings), or None."""
    window_s = PERIOD_WINDOW if window_s is None else window_s
    mask = history(run_, "time") <= window_s
    crossings = pipeline.zero_crossings(history(run_, "time")[mask], history(run_, "tip_z_link1")[mask])
    return 2.0 * float(np.mean(np.diff(crossings))) if crossings.size >= 3 else None


def mode_peak(runs, scenario, link, n) -> float:
    """Peak root moment of ``link`` in the hard-impact run with ``n`` modes per beam."""
    return pipeline.summary(runs[mode_key(scenario, n)])["peak_root_moment_Nm"][link]


def initial_joint_rate(run_) -> float:
    """Norm of the joint rates just after capture, deg/s."""
    return float(np.degrees(np.linalg.norm([history(run_, f"rate_{j}")[0] for j in pipeline.joint_names(run_)])))


def peak_moment_away_from_singular(run_, margin=None):
    """Peak root bending moment of the continuous solution over the output
    intervals lying wholly more than ``margin`` s from any passage of the elbow
    through 0 or 180 deg (None if there is none)."""
    value = calm_root_moment(run_.result, PASSAGE_MARGIN if margin is None else margin)
    return None if math.isnan(value) else value


def oscillation_note(run_) -> str:
    """Sentence on the persisting link-1 bending oscillation of a controlled run."""
    tip = history(run_, "tip_z_link1")
    crossings = pipeline.zero_crossings(history(run_, "time"), tip - np.mean(tip))
    if crossings.size < 3:
        return ""
    period = 2.0 * float(np.mean(np.diff(crossings)))
    return (f" The torques do not die out: the controller holds the joints against the uncontrolled bending of the "
            f"booms, which carry the shuttle in a slow, lightly damped mode (period {g(period)} s from the link-1 tip "
            "deflection; 2 % damping takes many periods to remove it).")


def hard_versus_soft(hard: float, soft: float) -> str:
    """Sentence on whether the hard impact needs the larger torque, as the paper says."""
    if hard > soft:
        return f"As in the paper the hard impact needs more ({hard / soft:.2f} times the soft peak)."
    return (f"Unlike the paper, our soft capture needs {soft / hard:.2f} times the hard peak: in the reconstructed "
            "approach the end effector already moves with the grapple point, and the hard approach direction "
            "(not given by the paper) partly cancels those joint rates; the torque follows the post-impact rates.")


def modal_indices(model) -> list[int]:
    """Velocity indices of all modal coordinates of a model."""
    return [b.idx_modes_v + k for b in model.bodies if b.n_modes for k in range(b.n_modes)]


def velocity_names(model) -> list[str]:
    """A name for each velocity coordinate: base v_x.. w_z, joint rates, modal rates."""
    names = [""] * model.nv
    for b in model.bodies:
        if b.joint == _core.JointType.FREE:
            for k, n in enumerate(["v_x", "v_y", "v_z", "w_x", "w_y", "w_z"]):
                names[b.idx_v + k] = f"{b.name} {n}"
        elif b.joint == _core.JointType.REVOLUTE:
            names[b.idx_v] = f"{b.name} joint rate"
        for k in range(b.n_modes):
            names[b.idx_modes_v + k] = f"{b.name} mode {k + 1} rate"
    return names


def impact_table(runs) -> list[list[str]]:
    """Chaser velocities before and after the hard impact of scenario 1, rigid and flexible."""
    s1 = runs["scenario1_hard_uncontrolled"]
    chaser, _ = s1.scenario.pre_impact("hard")
    before = np.asarray(chaser.v)
    flex = np.asarray(s1.result.impact_result.v_chaser)
    rig = np.asarray(runs["scenario1_hard_rigid_impact"].result.impact_result.v_chaser)
    rows = []
    for name, b, r, f in zip(velocity_names(s1.scenario.chaser), before, rig, flex):
        if max(abs(b), abs(r), abs(f)) < 1e-12:
            continue  # out-of-plane coordinates of the planar case
        unit = "deg/s" if ("joint" in name or " w_" in name) else "m/s"
        scale = DEG if unit == "deg/s" else 1.0
        rows.append([name, unit, g(b * scale, 4), g(r * scale, 4), g(f * scale, 4)])
    for label, key in (("kinetic energy before", "kinetic_before"), ("kinetic energy after", "kinetic_after")):
        rows.append([label, "J", "", g(getattr(runs["scenario1_hard_rigid_impact"].result.impact_result, key), 4),
                     g(getattr(s1.result.impact_result, key), 4)])
    return rows


def mode_rows(runs, scenario) -> list[list[str]]:
    """Peak moments, tip deflections, singular crossing and final pitch per mode count."""
    rows = []
    for n in MODES:
        r = runs[mode_key(scenario, n)]
        s = pipeline.summary(r)
        rows.append([str(n), g(s["peak_root_moment_Nm"]["link1"]), g(s["peak_root_moment_Nm"]["link2"]),
                     g(s["peak_tip_deflection_m"]["link1"]), g(s["peak_tip_deflection_m"]["link2"]),
                     g(tip_period(r)), g(first_straight(r)), g(s["attitude_drift_deg"]["pitch"]),
                     g(s["energy_J"]["dissipated"]),
                     f"{r.elapsed:.1f}"])
    return rows


def shape_rows(runs, scenario) -> list[list[str]]:
    """Per function count: peak tip deflections, peak root moments and run time of
    the clamped-free modes beside the tip-load shapes (``runs``: one beam model)."""
    rows = []
    for n in MODES:
        pair = [runs[mode_key(scenario, n)], runs[tip_load_key(scenario, n)]]
        s = [pipeline.summary(r) for r in pair]
        row = [str(n)]
        for family in ("peak_tip_deflection_m", "peak_root_moment_Nm"):
            for link in ("link1", "link2"):
                row += [g(s[0][family][link]), g(s[1][family][link])]
        rows.append(row + [f"{pair[0].elapsed:.2f}", f"{pair[1].elapsed:.2f}"])
    return rows


def rate_rows(runs) -> list[list[str]]:
    """Base pitch rate (relative to the orbital frame) before and after each impact."""
    rows = []
    for key in ("scenario1_hard_uncontrolled", "scenario1_soft_uncontrolled", "scenario2_hard_uncontrolled",
                "scenario2_soft_uncontrolled", "scenario3_hard_uncontrolled", "scenario3_soft_uncontrolled"):
        r = runs[key]
        chaser, _ = r.scenario.pre_impact(r.result.impact)
        rows.append([r.scenario.name, r.result.impact, g(math.degrees(np.asarray(chaser.v)[4]), 4),
                     g(math.degrees(np.asarray(r.result.v)[0, 4]), 4),
                     g(math.degrees(r.scenario.chaser.orbit.rate), 4)])
    return rows


def energy_rows(runs) -> list[list[str]]:
    """Energy check of scenario 1 hard impact with and without damping."""
    rows = []
    for label, key in (("no damping", "scenario1_hard_undamped"), ("2 % damping", "scenario1_hard_uncontrolled")):
        j = history(runs[key], "jacobi")
        n = max(2, j.size // 10)
        rows.append([label, g(j[0], 6), g(j[-1], 6), g(np.abs(j - j[0]).max() / abs(j[0]), 3),
                     g(j[0] - j[n], 3), g(j[-n - 1] - j[-1], 3)])
    return rows


def beam_column_ratio(kl: float) -> float:
    """Tip deflection of a cantilever under tip tension P and a transverse tip load,
    over the same without tension: 3 (kL - tanh kL) / (kL)^3, kL = L sqrt(P / EI)."""
    return 3.0 * (kl - math.tanh(kl)) / kl ** 3 if kl > 1e-6 else 1.0


def arm_tension(run_) -> dict:
    """Order-of-magnitude tension in link 2 just after capture: the centripetal pull
    m omega^2 r of everything beyond the elbow (mass m, centre of mass at r from the
    elbow) turning at the elbow rate omega; kL of link 2 and the beam-column ratio."""
    model, q, v = run_.model, np.asarray(run_.result.q)[0], np.asarray(run_.result.v)[0]
    states = _core.body_states(model, q, v)
    elbow = model.body_index("link2")
    beyond = [i for i, b in enumerate(model.bodies) if i > elbow and not b.flexible]
    masses = np.array([model.bodies[i].rigid.mass for i in beyond])
    centres = np.array([np.asarray(states[i]["position"]) + np.asarray(states[i]["rotation"]) @ np.asarray(
        model.bodies[i].rigid.com) for i in beyond])
    r = float(np.linalg.norm(masses @ centres / masses.sum() - np.asarray(states[elbow]["position"])))
    omega = abs(float(v[model.bodies[elbow].idx_v]))
    tension = float(masses.sum()) * omega ** 2 * r
    b = model.bodies[elbow].beam
    kl = b.length * math.sqrt(tension / b.ei_z)
    return {"mass": float(masses.sum()), "r": r, "omega": omega, "tension": tension, "kl": kl,
            "ratio": beam_column_ratio(kl), "ei": b.ei_z, "length": b.length}


def stiffening_rows(runs, stiffened) -> list[list[str]]:
    """Per main case: the engineering numbers with linear and with stiffened beams."""
    rows = []
    for scenario, controls in (("scenario1", (False,)), ("scenario2", (False, True)), ("scenario3", (False, True))):
        for control in controls:
            for impact in ("hard", "soft"):
                key = run_key(scenario, impact, control)
                lin, stf = pipeline.summary(runs[key]), pipeline.summary(stiffened[key])
                items = [(f"peak root moment {b} (N m)", lin["peak_root_moment_Nm"][b], stf["peak_root_moment_Nm"][b])
                         for b in lin["peak_root_moment_Nm"]]
                items += [(f"peak tip deflection {b} (m)", lin["peak_tip_deflection_m"][b],
                           stf["peak_tip_deflection_m"][b]) for b in lin["peak_tip_deflection_m"]]
                items.append(("first straight arm (s)", first_straight(runs[key]), first_straight(stiffened[key])))
                items.append(("pitch drift (deg)", lin["attitude_drift_deg"]["pitch"], stf["attitude_drift_deg"]["pitch"]))
                if control:
                    joints = [j for j in lin["joint_excursion_deg"]]
                    items.append(("peak joint torque (N m)", max(lin["peak_torque_Nm"][j] for j in joints),
                                  max(stf["peak_torque_Nm"][j] for j in joints)))
                for label, a, b in items:
                    change = "n/a" if a is None or b is None or a == 0 else f"{(b - a) / abs(a):+.0%}"
                    rows.append([key, label, g(a), g(b), change])
    return rows


def stiffening_section(doc, runs, stiffened):
    """How the stiffened beams change the study, and why."""
    doc.heading("Geometric stiffening: the paper's linear beams against foreshortening beams")
    doc.paragraph(
        "The paper's links are linear assumed-mode beams: their deflection does not shorten them, so an axial load "
        "does no work on a bent beam and cannot stiffen it. With geometric stiffening (the default beam model) a "
        "point at station s of a deflected beam sits at s - 1/2 int_0^s (w_y'^2 + w_z'^2), and everything (mass "
        "matrix, forces, Jacobians, energies) follows from that kinematics: a beam pulled by the centripetal force "
        "of the payload it carries, or spun about its root, is stiffer in bending. The test suite checks it against "
        "the exact beam-column, Southwell's rotating-beam coefficients and a geometrically exact finite-element "
        "model (Exudyn ANCF).")
    notes = []
    for scenario in ("scenario1", "scenario3"):
        key = run_key(scenario, "hard", False)
        lin, stf = runs[key], stiffened[key]
        t = arm_tension(lin)
        euler = math.pi ** 2 * t["ei"] / (4.0 * t["length"] ** 2)
        text = (f"{scenario}, hard impact: the {g(t['mass'])} kg beyond the elbow, its centre of mass {g(t['r'])} m "
                f"from it, turns at {g(t['omega'])} rad/s just after capture and pulls link 2 with about m omega^2 r = "
                f"{g(t['tension'])} N. For the {g(t['length'])} m boom (EI = {g(t['ei'])} N m^2) that is kL = "
                f"L sqrt(P/EI) = {g(t['kl'])}: under that tension a slowly applied transverse tip load deflects it "
                f"{g(t['ratio'])} times as much as without (the exact beam-column). ")
        tc = first_straight(lin)
        if tc is not None:
            before = lambda r: np.abs(history(r, "tip_z_link2")[window(r, max(0.0, tc - 13.0), tc)]).max()  # noqa: E731
            a, b = before(lin), before(stf)
            text += (f"In the 13 s before the first straight-arm passage ({g(tc)} s with linear beams, "
                     f"{g(first_straight(stf))} s stiffened), where the links bend quasi-statically as the payload "
                     f"swings, the peak link-2 tip deflection is {g(a)} m linear and {g(b)} m stiffened ({b / a:.0%}). ")
        peak = lambda r: max(pipeline.summary(r)["peak_root_moment_Nm"].values())  # noqa: E731
        def passages(r):
            n = pipeline.singular_crossings(r)["kinds"].count("straight")
            return "once" if n == 1 else f"{n} times"
        text += (f"Over the run the peak root moment is {g(peak(lin))} N m linear and {g(peak(stf))} N m stiffened, "
                 f"and the elbow passes through the straight arm {passages(lin)} with linear beams and "
                 f"{passages(stf)} stiffened. Link 2's Euler load (clamped-free, pi^2 EI/(4 L^2)) is {g(euler)} N.")
        notes.append(text)
    notes.append(
        "Why the straight arm matters most: a linear beam keeps its full length when it bends, so a straight arm is a "
        "rigid stop for motion along it, and the payload's momentum along the arm is arrested by the bending it "
        "excites within a fraction of a second (the moment spikes of the linear runs). A foreshortening beam under "
        "end compression bows and shortens, as a beam-column near its Euler load does, so the arm yields along its "
        "length; under tension it is stiffer in bending. Where the links only vibrate after the impact (periods of a "
        "second or so) the tension is small against their dynamic stiffness and the two models agree.")
    doc.bullets(notes)
    doc.table(["Case", "Quantity", "Linear beams", "Geometric stiffening", "Change"], stiffening_rows(runs, stiffened))


def write_report(all_runs, figs, out: Path, quick: bool, elapsed: float, reconstruction=None) -> Path:
    """report.md and report.html in ``out`` from the runs and figures."""
    def rel(p):
        return str(Path(p).relative_to(out)) if p else None

    runs, stiffened = beam_view(all_runs, False), beam_view(all_runs, True)
    recon_values = {} if reconstruction is None else {k: reconstruction_values(t) for k, (_, t) in reconstruction.items()}

    doc = Document("Post-capture dynamics of a spacecraft-manipulator-payload system: reproduction of Cyril & Misra (2000)")
    t_end = history(runs["scenario1_hard_uncontrolled"], "time")[-1]
    doc.paragraph(f"{len(all_runs)} runs ({len(runs)} with the paper's linear beams, {len(stiffened)} with geometric "
                  f"stiffening), {g(t_end)} s after capture each, computed in {elapsed:.0f} s. "
                  "Every number below is computed from these runs when the report is written. Time histories of every "
                  "run (CSV, NPZ) and their summaries (JSON) are in `runs/`; figures in `figures/`.")
    if quick:
        doc.paragraph("**Quick run**: horizons shortened to a few seconds, so the events the paper reports at 45 s and "
                      "100 s are not reached and the comparison below is not meaningful. Run without `--quick` for the study.")
    doc.heading("The paper's results beside ours")
    doc.paragraph("The configuration is reconstructed (the paper's Figs. 1-2 are missing; every chosen value is "
                  "justified in the scenario files), so agreement in magnitude and shape is the goal. No parameter was "
                  "tuned to match a number. The right column explains each difference by physics.")
    doc.table(["Quantity", "Paper", "Ours, linear beams (the paper's model)", "Ours, geometric stiffening",
               "Why they differ (or agree)"],
              [[*lin[:3], stiff[2], lin[3]] for lin, stiff in zip(
                  comparison_rows(runs, recon_values.get("linear")), comparison_rows(stiffened, recon_values.get("stiffened")))])
    doc.paragraph("The right column explains the linear-beam values against the paper; the section on geometric "
                  "stiffening below explains how and why the stiffened beams differ.")

    doc.heading("Figures in the style of the paper (solid: hard impact, dashed: soft impact)")
    for key, caption in (
            ("fig3_scenario1", "Fig. 3 analogue. Scenario 1, uncontrolled: joint rotations and tip deflections."),
            ("fig4_scenario2", "Fig. 4 analogue. Scenario 2, uncontrolled: appendage rotation theta5 and tip deflections."),
            ("fig5_scenario2_controlled", "Fig. 5 analogue. Scenario 2, controlled: joint rotations."),
            ("fig6_scenario2_torques", "Fig. 6 analogue. Scenario 2, controlled: control torques (base pitch torque "
                                       "from reaction wheels/thrusters; joint motors)."),
            ("fig7_scenario3", "Fig. 7 analogue. Scenario 3, uncontrolled: station pitch, joint rotations, root moments."),
            ("fig8_scenario3_controlled", "Fig. 8 analogue. Scenario 3, controlled: joint rotations and control torques.")):
        doc.image(rel(figs[key]), caption)
        doc.image(rel(figs[key + STIFFENED]), "The same, hard impact: the paper's linear beams (dashed) against "
                                              "geometric stiffening (solid).")

    doc.heading("Frames of the plotted angles and the initial attitude rate")
    doc.bullets([
        "pitch (the paper's theta1): attitude of the mother spacecraft (station) relative to the orbital frame, which "
        "rotates at the orbital rate (x along-track, y orbit normal, z radial outward); positive about +y.",
        "theta link1 (theta2, shoulder): link 1 relative to the spacecraft body frame.",
        "theta link2 (theta3, elbow): link 2 relative to the deformed tip frame of link 1 (it follows link 1's tip slope); "
        "0 is the straight, singular arm.",
        "theta end_effector (theta4, wrist): the end-effector link (and, after capture, the payload welded to it) relative "
        "to the deformed tip frame of link 2.",
        "theta appendage (theta5): the appendage relative to the satellite body.",
        "Tip deflections: transverse (in-plane, local z) displacement of a link's tip in its root frame; root moments "
        "EI w''(0).",
        "All plotted angles are the post-capture values from t = 0 at capture; joint angles include their initial values.",
    ])
    doc.paragraph("The chaser floats with zero momentum relative to the orbital frame before capture, so its base rate "
                  "follows from the end-effector motion; the table gives it before and just after the impact (relative "
                  "to the orbital frame; add the orbital rate for the inertial rate).")
    doc.table(["Scenario", "Impact", "Base pitch rate before (deg/s)", "After (deg/s)", "Orbital rate (deg/s)"], rate_rows(runs))

    doc.heading("Energy check")
    doc.paragraph("The Jacobi integral (energy relative to the rotating orbital frame, including gravity-gradient "
                  "potential) must stay constant without damping and must decrease and then level off with 2 % "
                  "structural damping, the accuracy check the paper used.")
    doc.table(["Case", "J(0) (J)", "J(end) (J)", "max |J - J(0)| / J(0)", "lost in first 10 % of time (J)",
               "lost in last 10 % (J)"], energy_rows(runs))
    doc.image(rel(figs["energy_scenario1"]), "Scenario 1, hard impact: energies with and without structural damping.")

    doc.heading("Rigid versus flexible impact")
    doc.paragraph("Scenario 1 hard impact. Rigid impact: the arm's elastic coordinates are held during the impact only; "
                  "flexible impact (the paper's choice for all later runs): they take part in the impact solve.")
    doc.table(["Chaser coordinate", "Unit", "Before impact", "After, rigid impact", "After, flexible impact"],
              impact_table(runs))
    doc.image(rel(figs["impact_model_scenario1"]), "Post-capture response after a rigid and a flexible impact model.")

    doc.heading("Convergence in the number of modes per beam")
    doc.paragraph("The in-plane mode count of every beam is set by an override (`chaser.bodies[*].beam.modes_z`); "
                  "everything else is unchanged. Clamped-free modes converge slowly when the joints are free, so the "
                  "paper's one mode per link is checked here. Root moments depend on curvature, which assumed modes "
                  "converge more slowly than displacement.")
    header = ["Modes", "Peak moment link1 (N m)", "Peak moment link2 (N m)", "Peak tip link1 (m)", "Peak tip link2 (m)",
              f"Link-1 tip period, first {g(PERIOD_WINDOW)} s (s)", "Straight-arm crossing (s)", "Pitch drift (deg)",
              "Energy dissipated (J)", "Run time (s)"]
    for name in ("scenario1", "scenario3"):
        doc.paragraph(f"**{name}**, hard impact, uncontrolled:")
        doc.table(header, mode_rows(runs, name))
        doc.image(rel(figs[f"modes_{name}"]), f"{name}: response with 1 to 4 modes per beam.")
    doc.paragraph("The same study with geometric stiffening, in both families of bending shapes: the paper's "
                  "clamped-free modes (cf) and the tip-load shapes (tl: the static deflections under a tip force and a "
                  "tip moment, then clamped-clamped modes; `chaser.bodies[*].beam.bending_shapes = \"tip-load\"`). "
                  "The tip-load shapes give the static deflection under any tip load exactly, and at a given count "
                  "their highest frequency is lower, so they cost less to integrate. After these impulsive captures "
                  "the peaks are set by the beams' own vibration, which neither family resolves with few functions, "
                  "the root moments least.")
    shape_header = ["Functions"] + [f"{what} {link} {fam}" for what in ("Peak tip (m)", "Peak moment (N m)")
                                    for link in ("link1", "link2") for fam in ("cf", "tl")] + ["Run time cf (s)",
                                                                                               "Run time tl (s)"]
    for name in ("scenario1", "scenario3"):
        doc.paragraph(f"**{name}**, hard impact, uncontrolled, stiffened beams:")
        doc.table(shape_header, shape_rows(stiffened, name))

    stiffening_section(doc, runs, stiffened)
    if reconstruction is not None:
        reconstruction_section(doc, reconstruction)

    doc.heading("Motion of scenario 1 after the hard impact")
    doc.image(rel(figs["snapshots_scenario1"]), "Configurations in the orbital x-z plane (faint: early, dark: late); rigid bodies "
                                      "drawn as the uniform boxes with their inertia.")
    if figs["scenario1_hard_gif"]:
        doc.image(rel(figs["scenario1_hard_gif"]), "Animation of the planar motion.")
    else:
        doc.paragraph("Animation skipped: the pillow package (needed by matplotlib's GIF writer) is not installed.")

    md = out / "report.md"
    write_atomically(md, lambda p: p.write_text(doc.markdown()))
    write_atomically(md.with_suffix(".html"), lambda p: p.write_text(doc.html(base=out)))
    return md


def reproduce(out, quick: bool = False, progress: bool = True) -> Path:
    """Run every case, write the figures and ``report.md`` / ``report.html`` into
    ``out``; ``quick`` shortens every horizon to a smoke test. Returns report.md."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.monotonic()
    t_end = QUICK_T_END if quick else None
    runs = run_cases(cases(), out / "runs", t_end=t_end, progress=progress)
    if progress:
        sys.stderr.write("scenario 3 reconstruction campaign\n")
    reconstruction = run_reconstruction(out / "reconstruction", t_end=t_end, progress=progress)
    if progress:
        sys.stderr.write("figures and report\n")
    figs = figures(runs, out / "figures", GIF_FRAMES // 4 if quick else GIF_FRAMES)
    return write_report(runs, figs, out, quick, time.monotonic() - start, reconstruction)
