"""Every public name of the extension and of the Python package has a docstring.

pybind11 writes a signature line into each function's ``__doc__`` and a member list
into each enum's; neither counts as documentation here.
"""

import importlib
import inspect
import pkgutil
import re

import postcapture
from postcapture import _core

# pybind11's own members of every enum (the constructor from an int among them), not ours to document.
ENUM_BUILTINS = {"name", "value", "__init__"}


def own_text(name, doc):
    """The docstring without pybind11's signature lines and enum member list."""
    doc = (doc or "").split("Members:\n")[0]
    lines = [line for line in doc.splitlines()
             if not re.match(rf"\s*(\d+\. )?{re.escape(name)}\(", line) and line.strip() != "Overloaded function."]
    return "\n".join(lines).strip()


def is_enum(cls):
    return hasattr(cls, "__members__") and hasattr(cls, "__entries")


def core_names():
    """(qualified name, own docstring) of every public name of postcapture._core."""
    for name, obj in vars(_core).items():
        if name.startswith("_"):
            continue
        yield name, own_text(name, obj.__doc__)
        if not inspect.isclass(obj):
            continue
        if is_enum(obj):
            for member, (_, doc) in getattr(obj, "__entries").items():
                yield f"{name}.{member}", doc or ""
        for attr, value in vars(obj).items():
            documented = not attr.startswith("_") or attr in ("__init__", "__call__")
            if not documented or (is_enum(obj) and (attr in ENUM_BUILTINS or attr in obj.__members__)):
                continue
            # Constructors inherited from object (classes Python cannot create) have nothing to say.
            if attr == "__init__" and not type(value).__name__ == "instancemethod":
                continue
            yield f"{name}.{attr}", own_text(attr, value.__doc__)


def package_names():
    """(qualified name, docstring) of the Python package's public modules, functions, classes and methods."""
    for info in pkgutil.walk_packages(postcapture.__path__, "postcapture."):
        if any(part.startswith("_") for part in info.name.split(".")):
            continue  # _core is checked above; __main__ would run the command line
        module = importlib.import_module(info.name)
        yield info.name, module.__doc__ or ""
        for name, obj in vars(module).items():
            if name.startswith("_") or getattr(obj, "__module__", None) != info.name:
                continue
            if not (inspect.isfunction(obj) or inspect.isclass(obj)):
                continue
            yield f"{info.name}.{name}", obj.__doc__ or ""
            if inspect.isclass(obj):
                for attr, value in vars(obj).items():
                    if attr.startswith("_") or not (inspect.isfunction(value) or isinstance(value, (property, classmethod, staticmethod))):
                        continue
                    yield f"{info.name}.{name}.{attr}", inspect.getdoc(getattr(obj, attr)) or ""


def test_own_text_drops_pybind11_signatures():
    assert own_text("f", "f(x: int) -> int\n") == ""
    assert own_text("f", "f(x: int) -> int\n\nThe x, m.") == "The x, m."
    assert own_text("E", "Members:\n\n  A") == ""


def test_core_names_are_found():
    names = dict(core_names())
    # A sample across the kinds of name (the walk must reach them to check them).
    for name in ("Model", "Model.add_beam", "BeamProperties.ei_z", "JointType.FREE", "Model.__init__",
                 "FeedbackLinearization.__call__", "simulate", "scenario_keys", "IntegrationError"):
        assert name in names, name
    assert len(names) > 180


def test_every_core_name_has_a_docstring():
    missing = [name for name, doc in core_names() if not doc]
    assert missing == []


def test_beam_stiffness_docstrings_give_units():
    assert "N m^2" in _core.BeamProperties.ei_z.__doc__
    assert "N m^2" in _core.BeamProperties.ei_y.__doc__


def test_every_package_name_has_a_docstring():
    names = dict(package_names())
    assert "postcapture.model.beam" in names
    missing = [name for name, doc in names.items() if not doc.strip()]
    assert missing == []
