"""The paper study's analysis on its own: beam theory against the beam-column
problem solved here, the closed control loop against an integration of its
equation, functions of time histories on histories with known answers, the
case registry, the paper's values, and the report's Markdown reader and filters."""

import math
import tomllib

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from postcapture.scenario import scenario_path
from postcapture.study import agreement, beam_theory, cases, paper, render, second_order, signals
from postcapture.study.document import Document

# ------------------------------------------------------------------ beam theory

BETA1_L = 1.8751040687119611  # first clamped-free mode: cos(x) cosh(x) = -1


def test_first_clamped_free_root_solves_the_frequency_equation():
    assert math.cos(BETA1_L) * math.cosh(BETA1_L) == pytest.approx(-1.0, abs=1e-12)
    assert beam_theory.FIRST_CLAMPED_FREE_ROOT == BETA1_L


@pytest.mark.parametrize("length", [1.0, 7.5, 8.13])
def test_clamped_free_mode_has_the_textbook_curvature(length):
    """Scaled to a unit tip the first mode has phi''(0) = beta^2 (its usual form
    has tip value 2 and root curvature 2 beta^2), and int phi''^2 = beta^4 int phi^2
    = beta^4 L / 4 (that form has int phi^2 = L)."""
    beta = BETA1_L / length
    root, integral = beam_theory.clamped_free_mode(length)
    assert root == pytest.approx(beta ** 2, rel=1e-10)
    assert integral == pytest.approx(beta ** 4 * length / 4.0, rel=1e-9)


def test_moment_bound_inverts_the_energy_of_a_moment():
    length, ei = 8.13, 881.0
    energy = beam_theory.elastic_energy_of_moment(230.0, length, ei)
    assert beam_theory.moment_bound(energy, length, ei) == pytest.approx(230.0, rel=1e-12)
    # U grows as M^2 and falls as 1/EI; no energy, no moment.
    assert beam_theory.elastic_energy_of_moment(460.0, length, ei) == pytest.approx(4.0 * energy, rel=1e-12)
    assert beam_theory.elastic_energy_of_moment(230.0, length, 2.0 * ei) == pytest.approx(energy / 2.0, rel=1e-12)
    assert beam_theory.moment_bound(-1.0, length, ei) == 0.0


def beam_column_tip(length, ei, tension, force):
    """Tip deflection of a cantilever under axial tension and a transverse tip force,
    from EI w'''' - P w'' = 0 with w = A + B x + C exp(-kx) + D exp(k(x - L)) (the
    decaying exponentials keep the system well conditioned at large kL):
    w(0) = w'(0) = 0, no moment at the tip, and the tip shear EI w''' - P w' = -F."""
    k = math.sqrt(tension / ei)
    e = math.exp(-k * length)
    a = np.array([[1.0, 0.0, 1.0, e],
                  [0.0, 1.0, -k, k * e],
                  [0.0, 0.0, k ** 2 * e, k ** 2],
                  [0.0, -tension, 0.0, 0.0]])  # with EI k^2 = P the exponentials carry no shear
    coefficients = np.linalg.solve(a, [0.0, 0.0, 0.0, -force])
    return coefficients @ [1.0, length, e, 1.0]


@pytest.mark.parametrize("tension", [1e-3, 24.4, 515.0, 2e4])
def test_beam_column_ratio_matches_the_beam_column_solved_here(tension):
    length, ei, force = 8.13, 881.0, 1.0
    kl = beam_theory.tension_parameter(tension, length, ei)
    untensioned = force * length ** 3 / (3.0 * ei)
    assert beam_theory.beam_column_ratio(kl) == pytest.approx(beam_column_tip(length, ei, tension, force) / untensioned,
                                                              rel=1e-6)


def test_beam_column_ratio_tends_to_one_without_tension():
    # 3 (x - tanh x) / x^3 = 1 - 2 x^2 / 5 + ...
    assert beam_theory.beam_column_ratio(1e-3) == pytest.approx(1.0 - 0.4e-6, abs=1e-9)
    assert beam_theory.beam_column_ratio(0.0) == 1.0


def test_euler_load_is_where_the_compressed_cantilever_loses_its_stiffness():
    """Under compression P the tip ratio is 3 (tan u - u) / u^3, u = L sqrt(P/EI):
    it grows without bound as P approaches the clamped-free Euler load (u = pi/2)."""
    length, ei = 7.5, 3.8e6
    euler = beam_theory.euler_load_clamped_free(length, ei)
    assert beam_theory.tension_parameter(euler, length, ei) == pytest.approx(math.pi / 2, rel=1e-12)

    def compressed_ratio(p):
        u = beam_theory.tension_parameter(p, length, ei)
        return 3.0 * (math.tan(u) - u) / u ** 3

    assert compressed_ratio(0.5 * euler) < 3.0 < compressed_ratio(0.99 * euler)


# ------------------------------------------------------------------ the closed control loop

@pytest.mark.parametrize("zeta", [0.3, 1.0, 2.5])
def test_step_error_solves_the_closed_loop(zeta):
    omega = 0.5
    t = np.linspace(0.0, 40.0, 81)
    sol = solve_ivp(lambda _, y: [y[1], -2 * zeta * omega * y[1] - omega ** 2 * y[0]], (0.0, 40.0), [1.0, 0.0],
                    t_eval=t, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose([second_order.step_error(x, omega, zeta) for x in t], sol.y[0], atol=1e-8)


def test_critically_damped_loop_settles_in_5_83_over_omega():
    # (1 + x) exp(-x) = 0.02 at x = 5.8339...
    assert second_order.step_settling_time(1.0, 1.0) == pytest.approx(5.8339, abs=1e-4)
    assert second_order.step_settling_time(0.5, 1.0) == pytest.approx(2.0 * 5.8339, abs=2e-4)


@pytest.mark.parametrize("zeta", [0.3, 2.5])
def test_settling_time_is_the_last_exit_from_the_band(zeta):
    omega, fraction = 0.5, 0.02
    ts = second_order.step_settling_time(omega, zeta, fraction)
    assert abs(second_order.step_error(ts, omega, zeta)) == pytest.approx(fraction, rel=1e-6)
    later = np.linspace(ts + 1e-6, ts + 200.0, 20001)
    assert max(abs(second_order.step_error(x, omega, zeta)) for x in later) <= fraction


def test_the_reconstructed_gains_settle_within_the_papers_time():
    """Scenario 2's gains (its file's [control]) were chosen to meet the paper's
    statement that the joints settle within 20 s."""
    gains = tomllib.loads(scenario_path("scenario2").read_text())["control"]
    stated = paper.statements()["scenario2_settling"]
    assert second_order.step_settling_time(gains["frequency"], gains["damping"]) < stated.value


# ------------------------------------------------------------------ time histories

def test_settling_time_of_an_exponential_decay():
    t = np.linspace(0.0, 10.0, 10001)
    assert signals.settling_time(t, -np.exp(-t)) == pytest.approx(math.log(50.0), abs=1e-3)
    assert signals.settling_time(t, np.zeros_like(t) + 1.0) == pytest.approx(10.0)  # never settles: the last sample


def test_mean_period_of_a_sine():
    t = np.linspace(0.0, 20.0, 20001)
    assert signals.mean_period(t, np.sin(2 * np.pi * t / 1.7)) == pytest.approx(1.7, rel=1e-4)
    assert signals.mean_period(t, np.sin(2 * np.pi * t / 30.0)) is None  # one crossing only


def test_window_is_closed_at_both_ends():
    t = np.arange(6.0)
    assert signals.window(t, 1.0, 3.0).tolist() == [False, True, True, True, False, False]


def test_energy_budget_is_the_most_elastic_energy_the_jacobi_integral_leaves():
    jacobi = np.array([5.0, 4.0, 3.0])
    gravitational = np.array([1.0, 0.5, 2.0])
    assert signals.energy_budget(jacobi, gravitational) == 4.5


def test_energy_check_of_a_linear_loss():
    j = 10.0 - 0.1 * np.arange(31)  # 0.1 J lost per sample
    check = signals.energy_check(j)
    assert check["first"] == 10.0 and check["last"] == pytest.approx(7.0)
    assert check["drift"] == pytest.approx(0.3)
    assert check["lost_first"] == pytest.approx(0.3) and check["lost_last"] == pytest.approx(0.3)  # 3 samples a tenth


# ------------------------------------------------------------------ agreement

def test_spread_ignores_values_that_are_not_finite():
    s = agreement.spread([3.0, np.nan, 1.0, np.inf, 2.0, 10.0])
    assert (s.low, s.high, s.median, s.count) == (1.0, 10.0, 2.5, 4)
    assert agreement.spread([np.nan]) == agreement.Spread(None, None, None, 0)


def test_within_factor_of_a_target():
    mask = agreement.within_factor([4.41, 4.39, 9.89, 9.91, 6.6, np.nan], 6.6, 1.5)
    assert mask.tolist() == [True, False, True, False, True, False]


def test_relative_change():
    assert agreement.relative_change(2.0, 3.0) == pytest.approx(0.5)
    assert agreement.relative_change(-2.0, -3.0) == pytest.approx(-0.5)
    assert agreement.relative_change(0.0, 1.0) is None and agreement.relative_change(None, 1.0) is None


# ------------------------------------------------------------------ the case registry

def test_every_case_has_one_key_and_every_linear_case_a_stiffened_twin():
    specs = cases.all_cases()
    keys = [s.key for s in specs]
    assert len(keys) == len(set(keys))
    linear = {s.key[:-len(cases.LINEAR)] for s in specs if not s.geometric_stiffening}
    assert all(s.key.endswith(cases.LINEAR) for s in specs if not s.geometric_stiffening)
    stiffened = {s.key for s in specs if s.geometric_stiffening}
    assert linear <= stiffened
    # The main cases, the rigid-impact and undamped runs, and 2..4 modes for each mode-study scenario.
    n_main = sum(len(controls) * len(cases.IMPACTS) for _, controls in cases.MAIN_CASES)
    assert len(linear) == n_main + 2 + len(cases.MODE_STUDY_SCENARIOS) * (len(cases.MODES) - 1)
    # The fitted shapes are run with stiffened beams only, up to the converged count.
    assert stiffened - linear == {cases.fitted_key(name, n) for name in cases.MODE_STUDY_SCENARIOS
                                  for n in cases.FITTED_SHAPES}


def test_beam_view_splits_the_runs_by_beam_model():
    runs = {s.key: s for s in cases.all_cases()}
    linear, stiffened = cases.beam_view(runs, False), cases.beam_view(runs, True)
    assert len(linear) + len(stiffened) == len(runs)
    assert all(not s.geometric_stiffening and runs[k + cases.LINEAR] is s for k, s in linear.items())
    assert all(s.geometric_stiffening for s in stiffened.values())


def test_mode_study_keys_and_overrides():
    runs = {s.key: s for s in cases.all_cases()}
    for name in cases.MODE_STUDY_SCENARIOS:
        assert cases.mode_key(name, 1) == cases.run_key(name, "hard", False)
        for n in cases.MODES[1:]:
            spec = runs[cases.mode_key(name, n)]
            assert spec.overrides() == {"chaser.bodies[*].beam.modes_z": n}
            assert spec.output_rate == cases.MODE_OUTPUT_RATE


# ------------------------------------------------------------------ the paper's values

def test_each_paper_value_is_in_its_words_with_a_place():
    statements = paper.statements()
    assert len(statements) >= 10
    for s in statements.values():
        assert s.place == "text" or s.place in {f"Fig. {n}" for n in range(3, 9)}, s
        if s.value is not None:
            spelled = {f"{s.value:g}", f"{s.value:.0e}".replace("e+0", "e")}
            assert any(w in s.stated for w in spelled) and s.unit in s.stated, s
        if s.at_s is not None:
            assert f"{s.at_s:g} s" in s.stated, s


def test_a_misspelt_field_of_a_paper_statement_is_named():
    with pytest.raises(ValueError, match=r"\[x\]"):
        paper.parse_statements('[x]\nstated = "about 1 s"\nplace = "Fig. 3"\nvalu = 1.0\n')


# ------------------------------------------------------------------ the report's Markdown and filters

def test_number_and_cell_filters():
    assert render.number(None) == "n/a" and render.number(0.000123456) == "0.000123"
    assert render.number(1.234e5) == "1.23e+05" and render.number(44.64, 2) == "45"
    assert render.formatted(0.126, ".0%") == "13%" and render.formatted(None, ".0%") == "n/a"
    assert render.cell("a |x|\n   b") == "a \\|x\\| b"
    assert render.spread_text(agreement.spread([1.0, 2.0, 4.0])) == "1 to 4 (median 2, 3 cases)"
    assert render.spread_text(agreement.spread([])) == "none"


def test_hard_versus_soft_says_which_needs_more():
    template = render.environment().from_string(
        '{% from "macros.md.j2" import hard_versus_soft %}{{ hard_versus_soft(h, s) }}')
    assert "As in the paper the hard impact needs more (2.00 times" in template.render(h=2.0, s=1.0)
    assert "Unlike the paper, our soft capture needs 1.25 times the hard peak" in template.render(h=2.0, s=2.5)


SOURCE = """# Title

Prose that wraps
   across lines,   with `code`.

- an item
  continued
- another

| a | b \\| c |
|---|---|
| 1 | \\|x\\| |

![A caption (with parentheses).](figures/x.png)

## Heading
"""


def test_markdown_is_read_into_blocks_and_written_back():
    doc = Document.parse(SOURCE)
    assert doc.title == "Title"
    assert doc.blocks == [("p", "Prose that wraps across lines, with `code`."),
                          ("ul", ["an item continued", "another"]),
                          ("table", ["a", "b | c"], [["1", "|x|"]]),
                          ("img", "figures/x.png", "A caption (with parentheses)."),
                          ("h", 2, "Heading")]
    again = Document.parse(doc.markdown())
    assert again.blocks == doc.blocks and again.markdown() == doc.markdown()


@pytest.mark.parametrize("source, message", [
    ("no title", "starts with its title"),
    ("# T\n\n## Heading\nglued to prose\n", "stands alone"),
    ("# T\n\n| a | b |\n|---|---|\n| 1 |\n", "1 cells, its header 2"),
    ("# T\n\n| a |\n| b |\n", "rule"),
])
def test_malformed_markdown_is_an_error(source, message):
    with pytest.raises(ValueError, match=message):
        Document.parse(source)


def test_main_effects_band_each_level_and_count_the_agreeing_cases():
    """Four reconstructions over two unknowns: the bands and counts per level are
    those of the cases at that level, and a level with no agreeing case shows it."""
    from types import SimpleNamespace

    from postcapture.study import reconstruction as rec
    from postcapture.study.paper import statements

    paper = statements()
    pitch, moment = paper["scenario3_pitch"].value, paper["scenario3_root_moment"].value
    side = SimpleNamespace(key="payload.contact.offset", values=[[-5.0, 0.0, 0.0], [5.0, 0.0, 0.0]])
    base = SimpleNamespace(key="approach.chaser_base", values=["zero-momentum", "at-rest"])
    rows = [{"payload.contact.offset": [-5.0, 0.0, 0.0], "approach.chaser_base": "zero-momentum"},
            {"payload.contact.offset": [-5.0, 0.0, 0.0], "approach.chaser_base": "at-rest"},
            {"payload.contact.offset": np.array([5.0, 0.0, 0.0]), "approach.chaser_base": "zero-momentum"},
            {"payload.contact.offset": np.array([5.0, 0.0, 0.0]), "approach.chaser_base": "at-rest"}]
    # Pitch agrees at the first grapple side only, the moment in the zero-momentum cases only.
    values = {"rows": rows, "pitch": np.array([pitch, -pitch, 10 * pitch, 20 * pitch]),
              "calm": np.array([moment, 100 * moment, moment, 100 * moment])}
    effects = rec.main_effects([side, base], values)
    assert [e["key"] for e in effects] == [side.key, base.key]
    first, second = effects[0]["levels"]
    assert (first["level"], first["cases"], second["cases"]) == ("[-5, 0, 0]", 2, 2)
    assert (first["pitch"].low, first["pitch"].high) == (-pitch, pitch)
    assert (second["pitch"].low, second["pitch"].high) == (10 * pitch, 20 * pitch)
    assert first["agreeing"] == {"pitch": 2, "moment": 1, "both": 1}
    assert second["agreeing"] == {"pitch": 0, "moment": 1, "both": 0}  # ruled out by the pitch
    zero, rest = effects[1]["levels"]
    assert zero["agreeing"] == {"pitch": 1, "moment": 2, "both": 1}
    assert rest["agreeing"]["moment"] == 0
    assert (rest["calm"].low, rest["calm"].high) == (100 * moment, 100 * moment)
