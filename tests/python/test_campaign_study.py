"""A first study's campaign, as a new user runs it: a stopped (``--limit``)
campaign still reports what it ran, values held in every case (``[set]``,
``--set``), relative grids over arrays, pure grids without a seed, the ``[run]``
table of the documentation, ``--out`` naming a file, re-run commands without
machine paths, and round-off written as 0 as in the run summary."""

import html
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from postcapture import campaign, pipeline
from postcapture.campaign import report

ROOT = Path(__file__).resolve().parents[2]

BASE = """[campaign]
scenario = "scenario1"
impact = "hard"
t_end = 4.0
"""

SPEED = """
[parameters."approach.hard.speed"]
distribution = "uniform"
low = 0.05
high = 0.15
"""

# One parameter of each distribution, at values every case of scenario 1 can run
# (the cone's spin axis leaves the arm's plane: its cases fail, and say why).
DISTRIBUTIONS = {
    "uniform": SPEED,
    "normal": '[parameters."approach.hard.angle_deg"]\ndistribution = "normal"\nmean = 112.7\nstd = 5.0\n',
    "truncnormal": '[parameters."approach.hard.speed"]\ndistribution = "truncnormal"\nmean = 0.1\nstd = 0.02\n'
                   'low = 0.05\nhigh = 0.15\n',
    "loguniform": '[parameters."chaser.bodies[*].beam.damping_ratio"]\ndistribution = "loguniform"\n'
                  'low = 0.005\nhigh = 0.05\n',
    "choice": '[parameters."run.impact"]\ndistribution = "choice"\nvalues = ["soft", "hard"]\n',
    "grid": '[parameters."approach.hard.speed"]\ndistribution = "grid"\nlow = 0.05\nhigh = 0.15\nnum = 5\n',
    "cone": '[parameters."payload.initial.spin_axis"]\ndistribution = "cone"\naxis = [0.0, 1.0, 0.0]\n'
            'half_angle_deg = 3.0\n',
}


def write(tmp_path, text, name="c.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def cli(*args, cwd=None):
    """``postcapture campaign ARGS`` in a child process (its exit status, stdout, stderr)."""
    return subprocess.run([sys.executable, "-m", "postcapture", "campaign", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd)


def one_line_error(p, *parts):
    """The command failed as bad input should: exit status 2, one line on stderr
    holding each of ``parts``, no traceback."""
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in p.stderr, p.stderr
    for part in parts:
        assert part in lines[0], (part, lines[0])
    return lines[0]


# --limit: a stopped campaign reports what it ran -----------------------------

def test_envelope_with_limit_reports_the_cases_that_ran(tmp_path):
    """The issue's command: a limited grid draws its map over the points that ran."""
    p = cli("envelope", "--limit", 20, "--workers", 1, "--out", tmp_path / "out")
    assert p.returncode == 0, p.stderr
    page = html.unescape((tmp_path / "out" / "report.html").read_text())
    assert "20 of 399 cases" in page
    assert "Maps over the grid" in page and "20 of the grid's 399 points ran" in page
    assert "--resume continues" in p.stderr


def test_a_limited_grid_map_puts_each_case_at_its_point(tmp_path):
    """The map's cells hold the metric of the case run at that (speed, angle), as
    the table records its values, and NaN where no case ran."""
    c = campaign.load_campaign("envelope")
    outcome = campaign.run_campaign(c, tmp_path, workers=1, limit=25, progress=False)
    table = campaign.read_results(outcome.results)
    speed, angle = (p for p in c.parameters)
    z = report.grid_map(c, table, "peak_span_moment_link1")
    assert z.shape == (len(speed.values), len(angle.values))
    for row in table.to_pylist():
        i, j = speed.values.index(row[speed.key]), angle.values.index(row[angle.key])
        assert z[i, j] == row["peak_span_moment_link1"]
    assert np.isfinite(z).sum() == 25 and np.isnan(z).sum() == 399 - 25


@pytest.mark.parametrize("kind", DISTRIBUTIONS)
@pytest.mark.parametrize("limit", [1, 3])
def test_limit_works_for_every_distribution(tmp_path, kind, limit):
    path = write(tmp_path, BASE + "cases = 5\nseed = 4\n" + DISTRIBUTIONS[kind]
                 + '[allowables]\npeak_span_moment = { max = 2.0 }\n[retain]\nhistories = "worst"\n')
    c = campaign.load_campaign(path)
    outcome = campaign.run_campaign(c, tmp_path / "out", workers=1, limit=limit, progress=False)
    assert outcome.cases == limit and not outcome.complete
    page = campaign.write_report(c, campaign.read_results(outcome.results), tmp_path / "out").read_text()
    assert f"{limit} of 5 cases" in page


@pytest.mark.parametrize("name", ["montecarlo", "reconstruction"])
def test_limit_works_for_the_other_shipped_campaigns(tmp_path, name):
    c = campaign.load_campaign(name)
    outcome = campaign.run_campaign(c, tmp_path, workers=1, limit=4, progress=False)
    page = campaign.write_report(c, campaign.read_results(outcome.results), tmp_path).read_text()
    assert f"4 of {c.cases} cases" in page


# [set] and --set: values held in every case ---------------------------------

HELD = BASE + """cases = 3
seed = 2

[set]
"payload.bodies[0].mass" = 2000.0
approach.hard.angle_deg = 100.0
""" + SPEED


def test_set_table_holds_values_in_every_case(tmp_path):
    c = campaign.load_campaign(write(tmp_path, HELD))
    free = campaign.load_campaign(write(tmp_path, HELD.replace('"payload.bodies[0].mass" = 2000.0\n', ""), "f.toml"))
    speeds = set()
    for case in range(3):
        s = c.scenario(case)
        assert s.payload.total_mass() == 2000.0 and s.hard.angle == pytest.approx(math.radians(100.0))
        speeds.add(s.hard.speed)
        assert free.scenario(case).payload.total_mass() == 1000.0
    assert len(speeds) == 3  # the parameter still varies
    # The held mass reaches the run: the same approach loads the arm differently.
    assert campaign.run_case(c, 0)["contact_impulse"] != campaign.run_case(free, 0)["contact_impulse"]


def test_command_line_set_holds_a_value_and_wins_over_the_file(tmp_path):
    path = write(tmp_path, HELD)
    c = campaign.load_campaign(path, ["payload.bodies[0].mass=1500", "payload.bodies[0].inertia=[900, 800, 900]"])
    s = c.scenario(1)
    assert s.payload.total_mass() == 1500.0 and s.hard.angle == pytest.approx(math.radians(100.0))
    assert np.allclose(np.diag(s.payload.bodies[0].rigid.inertia), [900, 800, 900], rtol=0, atol=0)
    # A --set is part of what a resumed campaign must match.
    assert c.digest != campaign.load_campaign(path).digest


def test_command_line_set_reaches_the_case_rerun_and_the_report(tmp_path):
    path = write(tmp_path, BASE + "cases = 2\nseed = 2\n" + SPEED + "[allowables]\npeak_span_moment = { max = 2.0 }\n")
    p = cli(path, "--set", "payload.bodies[0].mass=2000", "--workers", 1, "--out", tmp_path / "out")
    assert p.returncode == 0, p.stderr
    page = html.unescape((tmp_path / "out" / "report.html").read_text())
    assert "--set 'payload.bodies[0].mass=2000' --case" in page  # quoted: brackets are shell patterns
    p = cli(path, "--set", "payload.bodies[0].mass=2000", "--case", 1, "--out", tmp_path / "one")
    assert p.returncode == 0, p.stderr
    spec = json.loads((tmp_path / "one" / "case1_case.json").read_text())
    assert ["payload.bodies[0].mass", "2000"] in spec["overrides"]
    summary = json.loads((tmp_path / "one" / "case1.json").read_text())
    assert ["payload.bodies[0].mass", "2000"] in summary["provenance"]["overrides"]


@pytest.mark.parametrize("held, message", [
    ('"approach.hard.sped" = 0.1', r'c.toml:10: set."approach.hard.sped" = 0.1: expected a value the scenario reader '
                                   r'accepts \(.*no such key here'),
    ('"payload.bodies[0].mass" = -1.0', r'c.toml:10: set."payload.bodies\[0\].mass" = -1.0: expected a value the '
                                        r'scenario reader accepts \(.*payload.bodies\[0\].mass = -1.0: expected'),
    ('"approach.hard.angle_deg" = "steep"', r'c.toml:10: set."approach.hard.angle_deg" = .steep.: expected a value the '
                                            r'scenario reader accepts \(.*expected a number'),
    ('"approach.hard.speed" = 0.1', r'c.toml:10: set."approach.hard.speed" = 0.1: expected a key no parameter varies '
                                    r'\(parameters."approach.hard.speed", line 12\)'),
    ('"approach.hard.speed" = { a = 1 }', r'c.toml:10: set."approach.hard.speed.a" = 1: expected a value the scenario'),
    ('"simulation.rtol" = 1e-6', r'c.toml:10: set."simulation.rtol" = 1e-06: expected a key not set by campaign.rtol'),
])
def test_bad_set_tables_are_named_by_line(tmp_path, held, message):
    text = BASE + "rtol = 1e-7\ncases = 2\nseed = 1\n\n[set]\n" + held + "\n" + SPEED
    with pytest.raises(campaign.CampaignError, match=message):
        campaign.load_campaign(write(tmp_path, text))


@pytest.mark.parametrize("assignment, parts", [
    ("approach.hard.speed", ["--set approach.hard.speed", "expected key=value"]),
    ("approach.hard.sped=1", ["--set approach.hard.sped=1", "approach.hard.sped = 1", "no such key here"]),
    ("approach.hard.angle_deg=abc", ["--set approach.hard.angle_deg=abc", "expected a number"]),
    ("approach.hard.speed=0.1", ["--set approach.hard.speed=0.1", "parameters.\"approach.hard.speed\"",
                                 "cannot be held and varied"]),
])
def test_bad_command_line_sets_are_one_line_errors(tmp_path, assignment, parts):
    path = write(tmp_path, BASE + "cases = 2\nseed = 1\n" + SPEED)
    one_line_error(cli(path, "--set", assignment, "--out", tmp_path / "out"), "postcapture campaign: error:", *parts)
    assert not (tmp_path / "out").exists()


# Relative grids over arrays ----------------------------------------------------

INERTIA_GRID = """
[parameters."payload.bodies[0].inertia"]
distribution = "grid"
relative = true
values = [0.9, 1.0, 1.2]
"""


def test_a_relative_grid_scales_every_element_of_an_array(tmp_path):
    c = campaign.load_campaign(write(tmp_path, BASE + INERTIA_GRID))
    base = [583.3, 500.0, 583.3]
    assert c.cases == 3
    for case, factor in enumerate([0.9, 1.0, 1.2]):
        applied = c.values(case)["payload.bodies[0].inertia"]
        assert applied == [x * factor for x in base]
        assert np.diag(c.scenario(case).payload.bodies[0].rigid.inertia).tolist() == applied
    outcome = campaign.run_campaign(c, tmp_path / "out", workers=1, progress=False)
    rows = campaign.read_results(outcome.results).to_pylist()
    assert [r["payload.bodies[0].inertia"] for r in rows] == [c.values(i)["payload.bodies[0].inertia"]
                                                              for i in range(3)]
    assert all(r["status"] == "ok" for r in rows)
    campaign.write_report(c, campaign.read_results(outcome.results), tmp_path / "out")


@pytest.mark.parametrize("values, message", [
    ('[0.9, "a"]', r'c.toml:9: parameters."payload.bodies\[0\].inertia".values = \[0.9, .a.\]: expected numbers'),
    ('[[0.9, 1.0], 1.1]', r'c.toml:9: parameters."payload.bodies\[0\].inertia".values = .*: expected numbers'),
])
def test_bad_relative_grids_are_named_by_line_and_key(tmp_path, values, message):
    with pytest.raises(campaign.CampaignError, match=message):
        campaign.load_campaign(write(tmp_path, BASE + INERTIA_GRID.replace("[0.9, 1.0, 1.2]", values)))


@pytest.mark.parametrize("values", ['[0.1, "fast"]', '[0.1, [0.1, 0.2]]', '[0.1, true]'])
def test_grid_values_of_mixed_kinds_are_named_by_line_and_key(tmp_path, values):
    """Values of one parameter fill one column: a mixture is refused where it is written."""
    text = BASE + f'[parameters."approach.hard.speed"]\ndistribution = "grid"\nvalues = {values}\n'
    with pytest.raises(campaign.CampaignError, match=r'c.toml:7: parameters."approach.hard.speed".values = .*: '
                                                     r'expected values of one kind'):
        campaign.load_campaign(write(tmp_path, text))


# A pure grid needs no seed -----------------------------------------------------

def test_a_pure_grid_needs_no_seed(tmp_path):
    c = campaign.load_campaign(write(tmp_path, BASE + DISTRIBUTIONS["grid"]))
    assert c.seed is None and c.cases == 5
    outcome = campaign.run_campaign(c, tmp_path / "out", workers=1, progress=False)
    table = campaign.read_results(outcome.results)
    assert table.column("approach.hard.speed").to_pylist() == np.linspace(0.05, 0.15, 5).tolist()
    assert table.schema.metadata[b"seed"] == b"none"
    campaign.write_report(c, table, tmp_path / "out")


def test_random_parameters_still_need_a_seed(tmp_path):
    with pytest.raises(campaign.CampaignError, match=r"c.toml:1: campaign.seed is missing: expected an integer from 0 "
                                                     r"to \d+ \(the seed of the random parameters\)"):
        campaign.load_campaign(write(tmp_path, BASE + "cases = 2\n" + SPEED))


# The [run] table of the documentation --------------------------------------------

def documented_campaigns():
    """Every TOML block holding a [campaign] table in the README and the
    campaigns page."""
    text = "".join((ROOT / name).read_text() for name in ("README.md", "docs/campaigns.md"))
    return [b for b in re.findall(r"```toml\n(.*?)```", text, re.S) if re.search(r"^\[campaign\]", b, re.M)]


def test_the_documented_run_table_is_documented():
    assert any(re.search(r"^\[run\]", b, re.M) for b in documented_campaigns())


@pytest.mark.parametrize("number", range(len(documented_campaigns())))
def test_documented_campaigns_parse(number):
    c = campaign.parse_campaign(documented_campaigns()[number], f"docs block {number}")
    assert c.cases >= 1


def test_the_run_table_sets_the_run_options(tmp_path):
    text = ('[campaign]\nscenario = "scenario1"\ncases = 1\nseed = 1\n\n[run]\nimpact = "soft"\nt_end = 3.0\n'
            'output_rate = 2.0\ncontrol = false\n')
    c = campaign.load_campaign(write(tmp_path, text))
    assert c.run == {"impact": "soft", "t_end": 3.0, "output_rate": 2.0, "control": False}
    with pytest.raises(campaign.CampaignError, match=r'c.toml:8: run.impact = .soft.: expected an option given once '
                                                     r'\(campaign.impact is set at line 2\)'):
        campaign.load_campaign(write(tmp_path, text.replace('scenario = "scenario1"', 'impact = "hard"\n'
                                                                                     'scenario = "scenario1"')))
    with pytest.raises(campaign.CampaignError, match=r"c.toml:8: run.t_end = -3.0: expected a positive number"):
        campaign.load_campaign(write(tmp_path, text.replace("t_end = 3.0", "t_end = -3.0")))
    with pytest.raises(campaign.CampaignError, match=r"c.toml:7: run.impactt = .soft.: expected no such key here"):
        campaign.load_campaign(write(tmp_path, text.replace("impact =", "impactt =")))


# --out naming a file -----------------------------------------------------------

@pytest.mark.parametrize("case", [[], ["--case", "0"]])
def test_out_naming_a_file_is_a_one_line_error(tmp_path, case):
    notes = write(tmp_path, "my notes\n", "notes.txt")
    path = write(tmp_path, BASE + "cases = 1\nseed = 1\n")
    one_line_error(cli(path, "--out", notes, "--workers", 1, *case), str(notes), "is a file, not a folder")
    assert notes.read_text() == "my notes\n"


# Re-run commands without machine paths ---------------------------------------------

def rerun_commands(page):
    return [html.unescape(c) for c in re.findall(r"<td>(postcapture campaign [^<]*)</td>", page)]


def test_rerun_commands_name_a_shipped_campaign_by_name(tmp_path):
    p = cli("envelope", "--limit", 3, "--workers", 1, "--out", "out", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    commands = rerun_commands((tmp_path / "out" / "report.html").read_text())
    assert commands and all(c.startswith("postcapture campaign envelope --case ") for c in commands), commands
    assert all(re.fullmatch(r"postcapture campaign envelope --case (\d+) --out out/case\1", c) for c in commands)


def test_rerun_commands_give_a_file_relative_to_the_working_folder(tmp_path):
    (tmp_path / "study").mkdir()
    path = write(tmp_path / "study", BASE + "cases = 2\nseed = 2\n" + SPEED
                 + "[allowables]\npeak_span_moment = { max = 2.0 }\n")
    p = cli(path, "--workers", 1, "--out", tmp_path / "out", cwd=tmp_path)  # both given as absolute paths
    assert p.returncode == 0, p.stderr
    commands = rerun_commands((tmp_path / "out" / "report.html").read_text())
    assert commands and all(re.fullmatch(r"postcapture campaign study/c.toml --case (\d+) --out out/case\1", c)
                            for c in commands), commands
    meta = campaign.read_results(tmp_path / "out" / "results.parquet").schema.metadata
    assert meta[b"campaign"] == b"study/c.toml"


# Round-off written as 0, as the run summary writes it -------------------------------

def test_round_off_drifts_are_written_as_zero_like_the_run_summary(tmp_path):
    """Scenario 1 is planar: roll and yaw stay zero to round-off. The campaign's
    table and the run's JSON summary write the same numbers for the same run."""
    c = campaign.load_campaign(write(tmp_path, BASE + "cases = 1\n"))
    row = campaign.run_case(c, 0)
    s = pipeline.summary(pipeline.run(c.scenario(0), **c.run_options(0)))
    for angle in ("roll", "yaw"):
        assert row[f"attitude_drift_{angle}"] == 0.0 == s["attitude_drift_deg"][angle]
        assert row[f"attitude_excursion_{angle}"] == 0.0 == s["max_attitude_excursion_deg"][angle]
    assert abs(row["attitude_drift_pitch"]) > 0.1
    assert row["attitude_drift_pitch"] == pytest.approx(s["attitude_drift_deg"]["pitch"], rel=1e-12)
    assert row["attitude_excursion_pitch"] == pytest.approx(s["max_attitude_excursion_deg"]["pitch"], rel=1e-12)
    assert not any(isinstance(v, float) and v != 0.0 and abs(v) < pipeline.ZERO for v in row.values())
