"""`postcapture run` as a first study meets it: messages that name a shipped
scenario by its file name, an unwritable --out refused before the run, an
interruption that says what stopped it, and --set studies that keep their own
files in a shared folder."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr

from postcapture import cli, pipeline, plots, results
from postcapture.scenario import SCENARIO_DIR, load_scenario, load_with_assignments

STEM = "scenario1_hard_flexible_uncontrolled"
BAD_ANGLE = "chaser.bodies[2].angle_deg=4011"  # beyond the ten turns the reader accepts


def error_line(stderr: str) -> str:
    """The one line of an error message (failing if there are more)."""
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    return lines[0]


def test_a_shipped_scenario_is_named_by_its_file_name(tmp_path, capsys):
    """As postcapture-sim names it: scenario1.toml, not the package's install path."""
    assert cli.main(["run", "scenario1", "--set", BAD_ANGLE, "--out", str(tmp_path)]) == 2
    line = error_line(capsys.readouterr().err)
    assert line.startswith("postcapture run: error: scenario1.toml (override): chaser.bodies[2].angle_deg = 4011")
    assert str(SCENARIO_DIR) not in line
    sim = subprocess.run([cli.sim_executable(), "scenario1", "--set", BAD_ANGLE, "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=60)
    assert line.split(": error: ", 1)[1] == error_line(sim.stderr).split(": error: ", 1)[1]
    # The loaded scenario says where it came from the same way (a path given stays a path).
    assert load_scenario("scenario1").source == "scenario1.toml"
    assert load_scenario(SCENARIO_DIR / "scenario1.toml").source == str(SCENARIO_DIR / "scenario1.toml")


@pytest.fixture
def unwritable(tmp_path):
    """A folder this process cannot write into: read-only by its mode, and immutable
    as well where the mode does not stop this user (root)."""
    folder = tmp_path / "locked"
    folder.mkdir()
    folder.chmod(0o555)
    immutable = False
    if os.access(folder, os.W_OK):
        try:
            immutable = subprocess.run(["chattr", "+i", str(folder)], capture_output=True).returncode == 0
        except FileNotFoundError:
            pass
        if not immutable:
            folder.chmod(0o755)
            pytest.skip("no way to make a folder unwritable for this user here")
    yield folder
    if immutable:
        subprocess.run(["chattr", "-i", str(folder)], check=True)
    folder.chmod(0o755)


@pytest.mark.parametrize("inside", ["", "new/sub"])
def test_an_unwritable_output_folder_fails_before_the_run(unwritable, inside):
    """The folder itself, or one to be made in it: one line naming --out and why,
    exit status 2, no traceback, and no run (its progress ticker never starts)."""
    out = unwritable / inside
    r = subprocess.run([sys.executable, "-m", "postcapture", "run", "scenario1", "--t-end", "1", "--out", str(out)],
                       capture_output=True, text=True, timeout=60)
    line = error_line(r.stderr)
    assert r.returncode == 2
    assert line.startswith(f"postcapture run: error: --out {str(out)!r}: cannot write") and "Traceback" not in r.stderr
    assert "denied" in line or "not permitted" in line


def test_ctrl_c_outside_the_integration_says_so(tmp_path, monkeypatch, capsys):
    """Ctrl-C while the figures are drawn (a KeyboardInterrupt that carries no
    text): the message says what interrupted the command, exit status 130."""
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(plots, "run_figures", interrupted)
    assert cli.main(["run", "scenario1", "--t-end", "0.5", "--out", str(tmp_path)]) == 130
    # The last line: the run's progress line comes before it.
    assert capsys.readouterr().err.splitlines()[-1] == "postcapture run: interrupted by Ctrl-C"


def test_an_interrupted_run_says_what_stopped_it_and_where():
    reached = xr.Dataset(coords={results.TIME: [0.0, 6.0, 12.5]})
    stop = pipeline.Interrupted(type("Reached", (), {"label": "scenario1 hard", "dataset": reached})())
    assert str(stop) == "scenario1 hard: interrupted by Ctrl-C at t = 12.5 s"


def test_set_studies_in_one_folder_keep_their_own_files(tmp_path, capsys):
    """Two --set studies into one --out: each its own stem (the plain one with a
    digest of its overrides), so neither overwrites the other; the same study
    again replaces its files, and its note names every one, figures included."""
    def study(mass):
        args = ["run", "scenario1", "--t-end", "0.5", "--set", f"payload.bodies[0].mass={mass}", "--out", str(tmp_path)]
        assert cli.main(args) == 0
        return capsys.readouterr().err

    assert "replacing" not in study(1100.0) + study(2000.0)
    summaries = {json.loads(p.read_text())["provenance"]["overrides"][0][1]: p for p in tmp_path.glob("*.json")}
    assert sorted(summaries) == ["1100.0", "2000.0"]
    stems = {mass: p.stem for mass, p in summaries.items()}
    assert stems["1100.0"] != stems["2000.0"] and all(s.startswith(STEM + "_set-") for s in stems.values())
    kinds = [".csv", ".npz", ".json", "_angles.png", "_tips.png", "_moments.png", "_energy.png"]
    for stem in stems.values():
        assert all((tmp_path / f"{stem}{kind}").is_file() for kind in kinds)
    kinetic = {mass: np.load(tmp_path / f"{stem}.npz")["kinetic"][0] for mass, stem in stems.items()}
    assert kinetic["1100.0"] != kinetic["2000.0"]  # two different studies, both kept

    notes = [line for line in study(2000.0).splitlines() if "replacing" in line]
    assert len(notes) == 1
    named = notes[0].split("replacing the earlier run's ", 1)[1].split(", ")
    assert sorted(named) == sorted(str(tmp_path / f"{stems['2000.0']}{kind}") for kind in kinds)


def test_the_stem_of_an_overridden_run_is_deterministic(tmp_path):
    plain = pipeline.run_stem(load_scenario("scenario1"))
    assert plain == STEM
    one = pipeline.run_stem(load_with_assignments("scenario1", ["approach.hard.speed=0.15"]))
    assert one == pipeline.run_stem(load_with_assignments("scenario1", ["approach.hard.speed=0.15"]))
    assert one != pipeline.run_stem(load_with_assignments("scenario1", ["approach.hard.speed=0.2"]))
    assert one.startswith(STEM + "_set-") and len(one) == len(STEM) + len("_set-") + 8
    # postcapture-sim names the same run's file in a folder by the same stem.
    sim = cli.sim_executable()
    subprocess.run([sim, "scenario1", "--t-end", "0.5", "--set", "approach.hard.speed=0.15", "--out", str(tmp_path)],
                   check=True, capture_output=True, timeout=120)
    assert (tmp_path / f"{one}.csv").is_file()
    # The run options still name the variant as the plain stem does.
    assert pipeline.run_stem(load_scenario("scenario1"), "soft", None, True) == "scenario1_soft_flexible_controlled"


def test_a_streamed_run_names_every_file_it_replaces(tmp_path, monkeypatch, capsys):
    """A run streamed to its CSV replaces that file as it starts, and says so then;
    saving names the rest (summary and figures): each file once."""
    monkeypatch.setattr(pipeline, "MEMORY_ROWS", 20)
    args = ["run", "scenario1", "--t-end", "3", "--out", str(tmp_path)]
    assert cli.main(args) == 0
    capsys.readouterr()
    assert cli.main(args) == 0
    notes = [line for line in capsys.readouterr().err.splitlines() if "replacing" in line]
    named = [p for line in notes for p in line.split("replacing the earlier run's ", 1)[1].split(", ")]
    assert sorted(named) == sorted(str(p) for p in tmp_path.iterdir())
    assert f"{STEM}.csv" in notes[0] and not (tmp_path / f"{STEM}.npz").exists()
