"""The report's figures: analogues of the paper's Figs. 3-8 (each also with its
hard-impact run in both beam models), the energy check, the impact models, the
mode study, and the motion of scenario 1 (snapshots and an animation)."""

from __future__ import annotations

from pathlib import Path

from .. import animation, plots
from ..files import save_figure
from ..plots import HARD, SOFT, Case
from .cases import MODE_STUDY_SCENARIOS, MODES, beam_view, mode_key, run_key
from .measures import history

GIF_FRAMES = 120  # animation frames
# The paper's symbols of the plotted angles (pitch of the mother spacecraft, then
# the joints from the shoulder; theta5 is scenario 2's appendage hinge).
PAPER_SYMBOLS = {"pitch": "θ1", "link1": "θ2", "link2": "θ3", "end_effector": "θ4", "appendage": "θ5"}
# The paper's figures: (scenario, controlled). Each also gets a companion figure
# of its hard-impact run with the linear beams against geometric stiffening.
PAPER_FIGURES = {"fig3_scenario1": ("scenario1", False), "fig4_scenario2": ("scenario2", False),
                 "fig5_scenario2_controlled": ("scenario2", True), "fig6_scenario2_torques": ("scenario2", True),
                 "fig7_scenario3": ("scenario3", False), "fig8_scenario3_controlled": ("scenario3", True)}
# Name suffix of the paper's figures redrawn with the stiffened beams beside the linear.
STIFFENED_FIGURE = "_stiffened"
LINEAR_STYLE = {"color": "tab:red", "linestyle": "--", "linewidth": 1.0}
# Curves of the mode study that nearly coincide stay apart by line style and
# width as well as colour (one style per mode count).
MODE_STYLES = [{"color": "k", "linewidth": 2.4, "linestyle": "-", "alpha": 0.5},
               {"color": "tab:blue", "linewidth": 1.4, "linestyle": "--"},
               {"color": "tab:orange", "linewidth": 1.2, "linestyle": "-."},
               {"color": "tab:green", "linewidth": 1.0, "linestyle": ":"}]


def figures(all_runs: dict, fig_dir: Path, gif_frames: int = GIF_FRAMES) -> dict:
    """Every figure of the report in ``fig_dir``; returns paths by name (None when not made)."""
    fig_dir.mkdir(parents=True, exist_ok=True)
    runs = beam_view(all_runs, False)
    d = {k: r.dataset for k, r in runs.items()}
    d_stiff = {k: r.dataset for k, r in beam_view(all_runs, True).items()}

    def pair(scenario, control):
        return [Case("hard impact", d[run_key(scenario, "hard", control)], HARD),
                Case("soft impact", d[run_key(scenario, "soft", control)], SOFT)]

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
        "fig5_scenario2_controlled": (pair("scenario2", True), angles + [theta5],
                                      "Scenario 2, controlled: joint rotations"),
        "fig6_scenario2_torques": (pair("scenario2", True), torques, "Scenario 2, controlled: control torques"),
        "fig7_scenario3": (pair("scenario3", False), angles + moments,
                           "Scenario 3, uncontrolled: station pitch, joints, bending moments"),
        "fig8_scenario3_controlled": (pair("scenario3", True), angles + torques,
                                      "Scenario 3, controlled: joints and torques"),
        "energy_scenario1": ([Case("2 % damping", d["scenario1_hard_uncontrolled"], HARD),
                              Case("no damping", d["scenario1_hard_undamped"],
                                   {"color": "tab:red", "linestyle": "-.", "linewidth": 0.6})],
                             plots.energy_panels(envelope=1.0), "Scenario 1, hard impact: energy check"),
        "impact_model_scenario1": ([Case("flexible impact", d["scenario1_hard_uncontrolled"], HARD),
                                    Case("rigid impact", d["scenario1_hard_rigid_impact"],
                                         {"color": "tab:green", "linestyle": ":"})],
                                   angles + tips, "Scenario 1, hard impact: rigid versus flexible impact model"),
    }
    out = {key: save_figure(plots.history_figure(c, p, title), fig_dir / f"{key}.png")
           for key, (c, p, title) in specs.items()}
    for key, (scenario, control) in PAPER_FIGURES.items():
        k = run_key(scenario, "hard", control)
        compare = [Case("linear beams (paper)", d[k], LINEAR_STYLE), Case("geometric stiffening", d_stiff[k], HARD)]
        _, panels, title = specs[key]
        # The case only ("Scenario 1, uncontrolled"): the full title would run under the legend.
        out[key + STIFFENED_FIGURE] = save_figure(
            plots.history_figure(compare, panels, f"{title.split(':')[0]}, hard impact: linear vs stiffened beams"),
            fig_dir / f"{key}{STIFFENED_FIGURE}.png")
    for name in MODE_STUDY_SCENARIOS:
        mode_cases = [Case(f"{n} mode{'s' if n > 1 else ''}", d[mode_key(name, n)], MODE_STYLES[n - 1]) for n in MODES]
        panels = (plots.angle_panels(names=["link2"], symbols=PAPER_SYMBOLS) + plots.tip_panels(names=links)
                  + plots.moment_panels(names=links, clip=0.95 if name == "scenario3" else None))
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
