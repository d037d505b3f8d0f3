site_name: postcapture
site_description: Postcapture dynamics of flexible spacecraft-manipulator-payload systems
docs_dir: docs
# make docs builds into build/site (build/ is not committed).
site_dir: build/site
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Home: index.md
  - Install: install.md
  - First run: first-run.md
  - Command line: command-line.md
  - Scenario files: scenario-reference.md
  - Bring your own arm: your-arm.md
  - Vocabulary: vocabulary.md
  - Campaigns: campaigns.md
  - Equations and conventions: equations.md
  - Known limitations: limitations.md
  - Tests: tests.md
  - Benchmarks: benchmarks.md
  - C API: c-api.md
  - Python API: python-api.md
# Generates the scenario-key and test tables from the code (tools/docs_hooks.py).
hooks:
  - tools/docs_hooks.py
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          # The installed package (make docs builds it first): its sources, and the
          # extension through its stubs, _core.pyi.
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
