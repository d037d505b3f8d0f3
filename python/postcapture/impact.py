"""Capture impact: the core's impact solver and the combined system.

``solve_impact`` is one KKT solve (weld or point contact, rigid or flexible
impact, optional restitution) and ``capture`` builds the combined system. The
states just before contact that the paper describes (a payload spinning at a
given rate; an end effector that moves with the grapple point, "soft", or at a
speed and angle to it, "hard") are a scenario's: ``Scenario.pre_impact("soft")``
returns the (chaser, payload) ``ImpactBody`` pair that runs start from.
"""

from ._core import (  # noqa: F401
    CapturedSystem,
    ContactModel,
    ImpactBody,
    ImpactOptions,
    ImpactResult,
    capture,
    solve_impact,
    solve_impact_paper_eq16,
    solve_impact_paper_eq21,
)
