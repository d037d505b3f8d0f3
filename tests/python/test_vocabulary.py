"""The vocabulary table (docs/vocabulary.md) holds: every name it gives for a
layer exists in that layer, so the table cannot drift from the code."""

import inspect
import pathlib
import re
import shutil
import subprocess
import sys
import sysconfig

import pytest

import postcapture as pc
from postcapture import _core

ROOT = pathlib.Path(__file__).resolve().parents[2]
COLUMNS = ("concept", "cpp", "toml", "cli", "python", "capi")


def rows():
    """The table's rows: one dict per concept, each layer's cell as its
    backquoted names (empty where the layer has none)."""
    out = []
    for line in (ROOT / "docs" / "vocabulary.md").read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != len(COLUMNS) or cells[0] in ("Concept", "---"):
            continue
        out.append({col: re.findall(r"`([^`]+)`", cell) if col != "concept" else cell
                    for col, cell in zip(COLUMNS, cells)})
    return out


ROWS = rows()
HEADERS = "\n".join(p.read_text() for p in (ROOT / "cpp" / "include").rglob("*.hpp"))
C_HEADER = (ROOT / "cpp" / "include" / "postcapture" / "postcapture.h").read_text()


def test_the_table_has_every_concept():
    assert len(ROWS) >= 15 and all(any(r[c] for c in COLUMNS[1:]) for r in ROWS)


def parameters(function) -> set:
    """The parameter names of a Python function or of a core function (whose
    signature pybind11 gives in the first line of its docstring)."""
    try:
        return set(inspect.signature(function).parameters)
    except ValueError:
        return set(re.findall(r"(\w+):", function.__doc__.splitlines()[0]))


@pytest.mark.parametrize("row", ROWS, ids=[r["concept"][:40] for r in ROWS])
def test_every_name_exists_in_its_layer(row, help_texts):
    for name in row["cpp"]:
        # Type::member, or a function with (parameter): each part declared in a header.
        for part in re.findall(r"\w+", name):
            assert re.search(rf"\b{part}\b", HEADERS), f"C++: {part} (of {name}) is in no header"
    keys = {k.path for k in _core.scenario_keys()}
    for key in row["toml"]:
        assert key in keys, f"scenario file: {key} is not a scenario key"
    for option in row["cli"]:
        for tool, text in help_texts.items():
            assert re.search(rf"{option}\b", text), f"{tool}: no {option}"
    for name in row["python"]:
        if m := re.fullmatch(r"(\w+)\((\w+)=?\)", name):  # a function and a parameter
            assert m.group(2) in parameters(getattr(pc, m.group(1))), name
        else:  # Class.attribute
            cls, attr = name.split(".")
            assert hasattr(getattr(pc, cls, None) or getattr(_core, cls), attr), name
    for name in row["capi"]:
        function, argument = re.fullmatch(r"(\w+)\((\w+)\)", name).groups()
        prototype = re.search(rf"\b{function}\(([^)]*)\)", C_HEADER)
        assert prototype and re.search(rf"\b{argument}\b", prototype.group(1)), name


@pytest.fixture(scope="module")
def help_texts():
    sim = shutil.which("postcapture-sim", path=sysconfig.get_path("scripts"))
    assert sim, "postcapture-sim is not installed beside the Python scripts"
    return {"postcapture run": subprocess.run([sys.executable, "-m", "postcapture", "run", "--help"],
                                              capture_output=True, text=True, check=True).stdout,
            "postcapture-sim": subprocess.run([sim, "--help"], capture_output=True, text=True, check=True).stdout}
