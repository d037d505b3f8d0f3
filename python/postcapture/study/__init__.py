"""The paper's study: every case of Cyril & Misra (2000), its figures and a
report that sets the paper's results beside ours (``postcapture reproduce``).

The cases (scenario x impact x control, plus the rigid-impact, undamped and
mode-count variants) are run by ``pipeline.run`` twice: with the paper's linear
beams, which reproduce the paper, and with geometric stiffening (the default
beam model), whose differences the report shows figure by figure. Every number
in the report is computed from those runs (or from the scenario data) when the
report is written.

The modules, in the order the report is made:

- ``cases``: the registry of runs and their keys;
- ``reproduction``: runs them, then writes the figures and the report;
- ``paper`` (with ``paper.toml``): the paper's published values, each with its place in the paper;
- ``beam_theory``, ``second_order``, ``signals``, ``agreement``: pure analysis
  (closed-form beam and control results, functions of time histories, spreads
  and agreement), tested on their own;
- ``measures``: those quantities of one run;
- ``comparison``, ``tables``, ``stiffening``, ``reconstruction``: the numbers of
  each section of the report;
- ``figures``: the report's figures;
- ``render`` (with ``templates/``) and ``document``: the prose and tables as
  jinja2 templates, rendered to Markdown and HTML.
"""

from .reproduction import reproduce  # noqa: F401
