"""The committed stubs python/postcapture/_core.pyi are those of the installed
extension: regenerated (tools/make_stubs.py, as make stubs does) and compared.

Skipped without pybind11-stubgen, and when the pybind11 or pybind11-stubgen
installed is not the version that wrote the committed file (their output differs
between versions: a difference would not mean the bindings changed).
"""

import importlib.util
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
STUBS = ROOT / "python/postcapture/_core.pyi"


def make_stubs():
    spec = importlib.util.spec_from_file_location("make_stubs", ROOT / "tools/make_stubs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_committed_stubs_are_current():
    if importlib.util.find_spec("pybind11_stubgen") is None:
        pytest.skip("pybind11-stubgen is not installed")
    tool = make_stubs()
    committed = STUBS.read_text()
    if committed.splitlines()[0] != tool.header().rstrip("\n"):
        pytest.skip(f"the committed stubs were written by other versions: {committed.splitlines()[0]}")
    assert tool.generate() == committed, "the stubs are stale: run make stubs"


def test_stubs_and_marker_ship_in_the_package():
    import postcapture

    installed = pathlib.Path(postcapture.__file__).parent
    assert (installed / "py.typed").exists()
    assert (installed / "_core.pyi").read_text() == STUBS.read_text()
