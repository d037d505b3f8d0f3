"""MkDocs hooks: tables generated from the code when the site is built.

``<!-- scenario-keys -->`` becomes the table of ``postcapture._core.scenario_keys()``
(the reader's own list, checked against the reader by tests/python/test_scenario_keys.py);
``<!-- test-files -->`` becomes what each test file proves, from its module docstring
or leading comment, with the names of its tests.
"""

import ast
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parent.parent


def cell(text):
    return text.replace("|", "\\|").replace("\n", " ")


def accepts(key):
    """What the reader accepts of a key, from the schema: its bounds or choices."""
    if key.choices:
        return ", ".join(f'"{c}"' for c in key.choices)
    if key.low == key.low and key.high != key.high:  # bounded below only
        return f"{'>' if key.low_open else '>='} {key.low:g}"
    if key.low == key.low:  # not NaN
        return f"{key.low:g} to {key.high:g}"
    return ""


def scenario_keys():
    from postcapture import _core

    rows = ["| key | type | unit | default | accepts | meaning | since |", "|---|---|---|---|---|---|---|"]
    for k in _core.scenario_keys():
        rows.append(f"| `{k.path}` | {cell(k.type)} | {cell(k.unit)} | {cell(k.default)} | {cell(accepts(k))} "
                    f"| {cell(k.meaning)} | {k.since} |")
    return "\n".join(rows)


def cpp_summary(path):
    """The leading // comment of a C++ test file and its TEST names."""
    text = path.read_text()
    lines = []
    for line in text.splitlines():
        line = line[2:].strip() if line.startswith("//") else ""
        if not line:
            break  # the first paragraph only (a usage line may follow)
        lines.append(line)
    summary = " ".join(lines)
    tests = re.findall(r"^TEST(?:_F|_P)?\((\w+),\s*(\w+)\)", text, re.M)
    return summary, [f"{suite}.{name}" for suite, name in tests]


def python_summary(path):
    """The module docstring of a pytest file (first paragraph) and its test functions."""
    tree = ast.parse(path.read_text())
    doc = (ast.get_docstring(tree) or "").split("\n\n")[0]
    tests = [n.name for n in tree.body if isinstance(n, ast.FunctionDef) and n.name.startswith("test_")]
    tests += [f"{c.name}.{n.name}" for c in tree.body if isinstance(c, ast.ClassDef)
              for n in c.body if isinstance(n, ast.FunctionDef) and n.name.startswith("test_")]
    return doc, tests


def test_files():
    rows = ["| file | what it proves | tests |", "|---|---|---|"]
    sources = [(p, cpp_summary) for p in sorted((ROOT / "tests/cpp").glob("*.cpp"))]
    sources += [(p, python_summary) for p in sorted((ROOT / "tests/python").glob("test_*.py"))]
    for path, summarize in sources:
        summary, tests = summarize(path)
        names = ", ".join(f"`{t}`" for t in tests) if tests else "(one program)"
        rows.append(f"| `{path.relative_to(ROOT)}` | {cell(summary)} | {names} |")
    return "\n".join(rows)


GENERATORS = {"<!-- scenario-keys -->": scenario_keys, "<!-- test-files -->": test_files}


def on_page_markdown(markdown, page, config, files):
    for marker, generate in GENERATORS.items():
        if marker in markdown:
            markdown = markdown.replace(marker, generate())
    return markdown
