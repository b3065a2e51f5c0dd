"""datamule: collision-free, drivable paths for data-collecting Dubins-car teams.

Plans and scenarios are the Python values of the project's JSON files (dicts, lists, floats),
so ``datamule.plan(...)`` has exactly the schema of a ``plan-k*.json`` written by
``datamule plan``::

    import datamule
    scenario = datamule.generate(nodes=12, obstacles=3, start_nodes=2, seed=1)
    plan = datamule.plan(scenario, k=2, preset="paper", seed=2)
    assert datamule.verify(plan) == []
    print(plan["metrics"]["full_time"])

Bad input raises :class:`DatamuleError` (a ``ValueError``) carrying the Rust message; a file
that cannot be read raises ``OSError`` (e.g. ``FileNotFoundError``). See docs/python.md.
"""

from ._datamule import (
    PAPER_SCENARIO,
    DatamuleError,
    __version__,
    export,
    generate,
    load_scenario,
    plan,
    replan,
    simulate,
    verify,
)

__all__ = [
    "PAPER_SCENARIO",
    "DatamuleError",
    "__version__",
    "export",
    "generate",
    "load_scenario",
    "plan",
    "replan",
    "simulate",
    "verify",
]
