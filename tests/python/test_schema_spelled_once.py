"""The scenario schema is the one place that spells the scenario file's keys
(issue: one schema). The reader asks for the names of
cpp/src/io/scenario_key_names.hpp, from which cpp/src/io/scenario_keys.cpp also
builds its paths; the Python package takes paths and units from the schema
(``_core.scenario_keys()``). Scenario files, docs, docstrings, tests and the
paper study (a user of the engine, which sets keys as a scenario file does) may
name keys."""

import ast
import re
from pathlib import Path

import postcapture as pc
from postcapture import _core
from postcapture.campaign.table import parameter_unit

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = {"scenario_keys.cpp", "scenario_key_names.hpp"}


def schema_parts():
    leaves, paths = set(), set()
    for k in _core.scenario_keys():
        path = k.path.replace("[*]", "")
        paths.add(path)
        leaves.update(path.split("."))
    return leaves, paths


def test_the_reader_spells_no_key():
    leaves, _ = schema_parts()
    found = []
    for f in sorted((ROOT / "cpp" / "src" / "io").glob("*.[ch]pp")):
        if f.name in SCHEMA:
            continue
        for n, line in enumerate(f.read_text().splitlines(), 1):
            found += [f"{f.name}:{n}: \"{lit}\"" for lit in re.findall(r'"([a-z_]+)"', line) if lit in leaves]
    # The choice values the reader maps to enums ("free", "revolute", ...) are not keys.
    assert not found, found


def test_the_python_package_spells_no_key_path():
    _, paths = schema_parts()
    package = Path(pc.__file__).parent
    found = []
    for f in sorted(package.rglob("*.py")):
        if "study" in f.relative_to(package).parts:
            continue
        tree = ast.parse(f.read_text())
        docstrings = {id(node.body[0].value) for node in ast.walk(tree)
                      if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef))
                      and node.body and isinstance(node.body[0], ast.Expr)
                      and isinstance(node.body[0].value, ast.Constant)}
        for node in ast.walk(tree):
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docstrings:
                text = re.sub(r"\[(\d+|\*)\]", "", node.value)
                if "." in text and text in paths:
                    found.append(f"{f.name}:{node.lineno}: {node.value!r}")
    assert not found, found


def test_campaign_columns_take_their_units_from_the_schema():
    # Units as scenario-reference.md documents them for these keys.
    assert parameter_unit("approach.hard.speed") == "m/s"
    assert parameter_unit("approach.hard.angle_deg") == "deg"
    assert parameter_unit("payload.bodies[0].mass") == "kg"
    assert parameter_unit("chaser.bodies[*].beam.ei_z") == "N m^2"
    assert parameter_unit("payload.initial.spin_rate_rpm") == "rpm"
    assert parameter_unit("payload.initial.velocity[0]") == "m/s"
    assert parameter_unit("orbit.altitude_km") == "km"
    assert parameter_unit("run.t_end") == ""
