"""Figures of capture runs, as matplotlib Figures.

Every function takes time histories as an ``xarray.Dataset``
(``postcapture.results``: ``Run.dataset``, what ``simulate`` returns), its
variables named as the CSV columns; a mapping of CSV columns (a run's NPZ file
read by ``numpy.load``) is taken as the Dataset ``results.as_dataset`` makes of
it. The paper's style: solid line hard impact, dashed line soft impact.

The figures are made with matplotlib's object-oriented API
(``matplotlib.figure.Figure``), so that importing this module leaves the
backend alone and no figure stays open in pyplot. They are returned, not
written: a notebook shows one as a cell's value (with ``%matplotlib inline``),
a script writes it with ``postcapture.files.save_figure`` or ``Figure.savefig``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from matplotlib.figure import Figure

from . import results

DEG = 180.0 / math.pi
HARD = {"color": "k", "linestyle": "-", "linewidth": 1.2}
SOFT = {"color": "tab:blue", "linestyle": "--", "linewidth": 1.2}


@dataclass
class Panel:
    """One axes: a column scaled by ``scale`` (e.g. ``DEG``) against time, or
    ``offset=True`` to plot the change from its first value. ``clip``: the axis
    spans this quantile of |y| (times 1.3), so that a few short spikes do not
    flatten the rest; the clipped peak is written in the panel. ``envelope``
    (s): plot the maximum over windows of that length, for a fast oscillation
    over a long run that would otherwise fill a band."""

    column: str
    ylabel: str
    scale: float = 1.0
    offset: bool = False
    clip: float | None = None
    envelope: float | None = None


def _window_max(t, y, width: float):
    """(window end times, max of y in each window of ``width`` s; the last window
    ends at t[-1])."""
    edges = np.arange(t[0], t[-1], width) if t[-1] > t[0] else np.array([t[0]])
    index = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, edges.size - 1)
    peaks = np.full(edges.size, -np.inf)
    np.maximum.at(peaks, index, y)
    keep = np.isfinite(peaks)
    return np.minimum(edges[keep] + width, t[-1]), peaks[keep]


@dataclass
class Case:
    """One line in every panel: a legend label, the histories (a Dataset, or a
    mapping of CSV columns) and matplotlib style."""

    label: str
    dataset: object
    style: dict = field(default_factory=dict)

    def __post_init__(self):
        self.dataset = results.as_dataset(self.dataset)


def history_figure(cases, panels, title: str = "", ncols: int = 2) -> Figure:
    """Grid of time-history panels, one line per case; panels whose column a case
    lacks are skipped for that case. Returns the Figure."""
    panels = list(panels)
    nrows = math.ceil(len(panels) / ncols)
    height = 2.4 * nrows + 0.6
    fig = Figure(figsize=(5.0 * ncols, height))
    axes = fig.subplots(nrows, ncols, squeeze=False, sharex=True)
    for ax, panel in zip(axes.flat, panels):
        spans, peak = [], 0.0
        for case in cases:
            if panel.column not in case.dataset.data_vars:
                continue
            t = case.dataset[results.TIME].values
            y = case.dataset[panel.column].values * panel.scale
            if panel.offset:
                y = y - y[0]
            if panel.envelope:
                t, y = _window_max(t, y, panel.envelope)
            ax.plot(t, y, label=case.label, **case.style)
            if panel.clip is not None and y.size:
                spans.append(np.quantile(np.abs(y), panel.clip))
                peak = max(peak, float(np.max(np.abs(y))))
        if spans and max(spans) > 0 and peak > 1.3 * max(spans):
            limit = 1.3 * max(spans)
            ax.set_ylim(-limit, limit)
            ax.text(0.02, 0.95, f"clipped: peaks up to {peak:.3g}", transform=ax.transAxes, fontsize=7, va="top")
        ax.set_ylabel(panel.ylabel)
        ax.grid(True, alpha=0.3)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("time after capture (s)")
    if len(panels) % ncols:
        axes[-2, len(panels) % ncols].xaxis.set_tick_params(labelbottom=True)
        axes[-2, len(panels) % ncols].set_xlabel("time after capture (s)")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    if handles:
        fig.legend(handles, labels, loc="upper right", fontsize=8, ncol=min(len(handles), 4))
    if title:
        fig.suptitle(title, x=0.02, ha="left", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 1.0 - 0.4 / height))
    return fig


def bodies_with(dataset, prefix: str) -> list[str]:
    """Body names that have a ``<prefix><name>`` variable, in column order."""
    return [c[len(prefix):] for c in results.as_dataset(dataset).data_vars if c.startswith(prefix)]


def angle_panels(dataset=None, names=None, symbols=None) -> list[Panel]:
    """Base pitch and the angles (deg) of the joints ``names`` (default: every
    ``theta_`` variable of ``dataset``); ``symbols`` maps "pitch" and joint names to the
    paper's symbols (e.g. θ1, θ2) put before the labels."""
    names = bodies_with(dataset, "theta_") if names is None else names
    symbols = symbols or {}

    def label(key, text):
        return f"{symbols[key]} {text}" if key in symbols else text

    return [Panel("pitch", label("pitch", "pitch (deg)"), DEG)] + [
        Panel(f"theta_{n}", label(n, f"{n} (deg)"), DEG) for n in names]


def tip_panels(dataset=None, names=None) -> list[Panel]:
    """In-plane tip deflection (m) of the flexible bodies ``names`` (default: all in ``dataset``)."""
    names = bodies_with(dataset, "tip_z_") if names is None else names
    return [Panel(f"tip_z_{n}", f"tip deflection {n} (m)") for n in names]


def moment_panels(dataset=None, names=None, clip=None) -> list[Panel]:
    """The largest bending moment along each flexible body of ``names`` (default:
    all in ``dataset``), by force summation (N m); ``clip`` as in Panel."""
    names = bodies_with(dataset, "span_moment_") if names is None else names
    return [Panel(f"span_moment_{n}", f"bending moment {n} (N m)", clip=clip) for n in names]


def torque_panels(dataset=None, names=None) -> list[Panel]:
    """Base pitch torque and the torques (N m) of the joints ``names`` (default: all in ``dataset``)."""
    names = bodies_with(dataset, "tau_") if names is None else names
    names = [n for n in names if not n.startswith("base_")]
    return [Panel("tau_base_y", "base pitch torque (N m)")] + [Panel(f"tau_{n}", f"torque {n} (N m)") for n in names]


def energy_panels(envelope=None) -> list[Panel]:
    """Total (Jacobi) energy, its change, and the elastic and kinetic energies;
    ``envelope`` (s): those two as their maxima over windows of that length (they
    exchange energy at the modal frequency, a band over a long run)."""
    over = f", max over {envelope:g} s" if envelope else ""
    return [Panel("jacobi", "Jacobi energy (J)"), Panel("jacobi", "change of Jacobi energy (J)", offset=True),
            Panel("elastic", f"elastic energy{over} (J)", envelope=envelope),
            Panel("kinetic", f"kinetic energy{over} (J)", envelope=envelope)]


def run_figures(dataset, label: str = "") -> dict:
    """The figures of one run by kind: "angles" (attitude and joint angles),
    "tips" (tip deflections), "moments" (bending moments), "energy" and, if any
    torque was applied, "torques"; from its Dataset (``Run.dataset``; or a
    mapping of CSV columns). ``postcapture run`` writes them as
    ``<stem>_<kind>.png`` (``pipeline.save``)."""
    ds = results.as_dataset(dataset)
    case = [Case(label, ds, HARD)]
    figures = {
        "angles": history_figure(case, angle_panels(ds), f"{label}: attitude and joint angles"),
        "tips": history_figure(case, tip_panels(ds), f"{label}: tip deflections"),
        "moments": history_figure(case, moment_panels(ds), f"{label}: bending moments"),
        "energy": history_figure(case, energy_panels(), f"{label}: energies"),
    }
    torques = [c for c in ds.data_vars if c.startswith("tau_")]
    if any(np.any(ds[c].values != 0.0) for c in torques):
        figures["torques"] = history_figure(case, torque_panels(ds), f"{label}: torques")
    return figures
