"""Old name of the local planner, kept for imports: see :mod:`stlctl.planner`."""

from stlctl.planner import (
    Constraint,
    LocalResult,
    PlanningSpace,
    SampleResult,
    gen_tree,
    plan_local,
    planning_space,
    sample,
    stlsat,
)

__all__ = [
    "Constraint",
    "LocalResult",
    "PlanningSpace",
    "SampleResult",
    "gen_tree",
    "plan_local",
    "planning_space",
    "sample",
    "stlsat",
]
