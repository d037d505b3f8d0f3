"""Scenario overrides and pickling: an overridden value reaches the model and the
run exactly as the same edit of the file would; bad overrides are named; scenarios
and models survive pickling bit for bit."""

import math
import pickle

import numpy as np
import pytest

from postcapture import _core
from postcapture.scenario import every_beam, load_scenario, scenario_path, toml_value


def edited(name, old, new):
    """The shipped scenario with one line of its text edited (the independent way)."""
    text = scenario_path(name).read_text()
    assert text.count(old) == 1, old
    return _core.parse_scenario(text.replace(old, new), f"{name} edited")


def mass_matrix(model, seed=0):
    q = model.neutral_configuration()
    q[7:] = np.random.default_rng(seed).normal(scale=0.2, size=q.size - 7)
    return _core.mass_matrix(model, q)


@pytest.mark.parametrize("key, value, old, new", [
    ("approach.hard.speed", 0.15, "speed = 0.1\n", "speed = 0.15\n"),
    ("payload.bodies[0].mass", 1100.0, "mass = 1000.0", "mass = 1100.0"),
    ("chaser.bodies[2].beam.ei_z", 900.0, "ei_z = 881.0\nmodes_z = 1\ndamping_ratio = 0.02\nei_y = 881.0\ngj = 677.7\n"
     "polar_inertia = 0.0888\n\n# The", "ei_z = 900.0\nmodes_z = 1\ndamping_ratio = 0.02\nei_y = 881.0\ngj = 677.7\n"
     "polar_inertia = 0.0888\n\n# The"),
    ("payload.initial.spin_rate_rpm", 0.7, "spin_rate_rpm = 0.5 ", "spin_rate_rpm = 0.7 "),
])
def test_override_equals_the_same_edit_of_the_file(key, value, old, new):
    over = load_scenario("scenario1", {key: value})
    ref = edited("scenario1", old, new)
    base = load_scenario("scenario1")
    assert over.overrides == [(key, toml_value(value))]
    for side in ("chaser", "payload"):
        assert np.array_equal(mass_matrix(getattr(over, side)), mass_matrix(getattr(ref, side)))
    assert (over.hard.speed, over.payload_spin.tolist()) == (ref.hard.speed, ref.payload_spin.tolist())
    a = _core.run_scenario(over, t_end=2.0)
    b = _core.run_scenario(ref, t_end=2.0)
    c = _core.run_scenario(base, t_end=2.0)
    assert np.array_equal(np.asarray(a.table), np.asarray(b.table))
    assert not np.array_equal(np.asarray(a.table), np.asarray(c.table))  # and it changes the run


def test_values_read_back_from_the_scenario():
    s = load_scenario("scenario1", {"approach.hard.speed": 0.15, "approach.hard.angle_deg": 100.0,
                                    "payload.bodies[0].mass": 1100.0, "chaser.bodies[*].beam.modes_z": 2,
                                    "impact.default": "soft"})
    assert s.hard.speed == 0.15
    assert s.hard.angle == pytest.approx(math.radians(100.0), rel=1e-15)
    assert s.payload.total_mass() == 1100.0
    assert [b.n_modes for b in s.chaser.bodies if b.flexible] == [2, 2]
    assert s.impact == "soft"


@pytest.mark.parametrize("overrides, message", [
    ({"approach.hard.speed": -1.0}, r"\(override\): approach.hard.speed = -1.0: expected a number from 0"),
    ({"approach.hard.sped": 1.0}, r"\(override\): approach.hard.sped = 1.0: expected no such key here"),
    ({"approach.hardd.speed": 1.0}, r"\(override\): approach.hardd.speed = 1.0: no key 'hardd' in approach"),
    ({"chaser.bodies[9].mass": 1.0}, r"chaser.bodies has 4 elements"),
    ({"chaser.bodies[*].beam.modes_z": 99}, r"chaser.bodies\[1\].beam.modes_z = 99: expected an integer from 0 to 12"),
    ({"payload.bodies[*].beam.modes_z": 1}, r"no element of the arrays marked \[\*\] has this key path"),
    ({"impact.default": "sofft"}, r"\(override\): impact.default = 'sofft': expected one of \"soft\" \"hard\""),
    ({"simulation.newton_jacobian": "exact"},
     r"simulation.newton_jacobian = 'exact': expected one of \"elastic\" \"difference-quotient\" \"structured\""),
    ({"approach..speed": 1.0}, r"expected a key path like"),
    ({"approach.hard.speed": object()}, r"expected a number, a boolean, a string"),
])
def test_bad_override_is_named(overrides, message):
    with pytest.raises(ValueError, match=message):
        load_scenario("scenario1", overrides)


def test_assignment_text_is_toml_and_a_bare_word_a_string():
    assert _core.parse_override(" approach.hard.speed = 0.15 ") == ("approach.hard.speed", "0.15")
    s = _core.load_scenario(str(scenario_path("scenario1")), [("impact.default", "soft")])
    assert s.impact == "soft"
    with pytest.raises(ValueError, match="expected key=value"):
        _core.parse_override("approach.hard.speed")
    with pytest.raises(ValueError, match="expected a TOML value"):
        _core.load_scenario(str(scenario_path("scenario1")), [("payload.initial.velocity", "[1, 2")])


def test_scenario_pickles_to_the_same_run():
    s = load_scenario("scenario2", {"approach.hard.speed": 0.12})
    back = pickle.loads(pickle.dumps(s))
    assert (back.text, back.source, back.overrides) == (s.text, s.source, s.overrides)
    a = _core.run_scenario(s, t_end=2.0, control=True)
    b = _core.run_scenario(back, t_end=2.0, control=True)
    assert np.array_equal(np.asarray(a.table), np.asarray(b.table))


@pytest.mark.parametrize("name, shapes", [("scenario1", None), ("scenario2", None), ("scenario3", None),
                                          ("scenario2", "tip-load")])
def test_models_pickle_exactly(name, shapes):
    s = load_scenario(name, every_beam(name, "bending_shapes", shapes) if shapes else None)
    captured = _core.run_scenario(s, t_end=0.1).system.model  # built by the capture, welded payload
    for model in (s.chaser, s.payload, captured):
        back = pickle.loads(pickle.dumps(model))
        assert (back.nq, back.nv) == (model.nq, model.nv)
        assert [b.name for b in back.bodies] == [b.name for b in model.bodies]
        for seed in range(3):
            assert np.array_equal(mass_matrix(back, seed), mass_matrix(model, seed))
        q = model.neutral_configuration()
        v = np.random.default_rng(1).normal(size=model.nv)
        assert np.array_equal(_core.bias_force(back, q, v), _core.bias_force(model, q, v))
