"""Figures in a notebook: importing the package leaves matplotlib's backend alone,
the plot functions return Figures (matplotlib's object-oriented API, nothing left
in pyplot's list of open figures) and write nothing; saving is the caller's."""

import os
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.animation import Animation
from matplotlib.figure import Figure

from postcapture import animation, pipeline, plots
from postcapture.files import save_figure


@pytest.fixture(scope="module")
def run():
    return pipeline.run("scenario1", t_end=2.0, output_rate=10.0)


def test_importing_the_package_keeps_the_backend_chosen():
    """A notebook's backend (here svg, chosen as Jupyter chooses its own: by
    MPLBACKEND) is still the backend after the figure modules are imported."""
    code = ("import matplotlib, postcapture.plots, postcapture.animation, postcapture.campaign, postcapture.study; "
            "print(matplotlib.get_backend())")
    env = {**os.environ, "MPLBACKEND": "svg"}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "svg"


def open_pyplot_figures():
    """Figures pyplot holds (none if pyplot was never imported)."""
    pyplot = sys.modules.get("matplotlib.pyplot")
    return pyplot.get_fignums() if pyplot else []


def test_plot_functions_return_figures_and_write_nothing(run, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = open_pyplot_figures()
    figures = plots.run_figures(run.dataset, "scenario1 hard")
    assert set(figures) == {"angles", "tips", "moments", "energy"}  # uncontrolled: no torques figure
    assert all(isinstance(f, Figure) for f in figures.values())
    # The angles figure: base pitch and the three joints, one line each, in degrees.
    axes = [ax for ax in figures["angles"].axes if ax.get_visible()]
    assert [ax.get_ylabel() for ax in axes] == ["pitch (deg)", "link1 (deg)", "link2 (deg)", "end_effector (deg)"]
    t, pitch = axes[0].lines[0].get_data()
    np.testing.assert_allclose(pitch, np.degrees(run.dataset["pitch"].values))
    snapshot = animation.snapshot_figure(run.model, run.dataset["time"].values, run.result.q, "scenario1")
    assert isinstance(snapshot, Figure) and snapshot.axes[0].lines
    assert list(tmp_path.iterdir()) == []
    assert open_pyplot_figures() == before


def test_returned_figures_and_animations_save_where_the_caller_says(run, tmp_path):
    fig = plots.history_figure([plots.Case("run", run.dataset, plots.HARD)], plots.tip_panels(run.dataset), "tips")
    path = save_figure(fig, tmp_path / "mine.png")
    assert path == tmp_path / "mine.png" and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    if not animation.pillow_available():
        pytest.skip("GIFs need pillow")
    from PIL import Image

    motion = animation.animate(run.model, run.dataset["time"].values, run.result.q, "scenario1", max_frames=5)
    assert isinstance(motion, Animation)
    with Image.open(animation.write_gif(motion, tmp_path / "mine.gif")) as gif:
        assert gif.format == "GIF" and gif.n_frames == 5
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine.gif", "mine.png"]  # no temporary left beside them

