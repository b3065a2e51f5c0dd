"""Type stubs of the extension module (the functions are documented in docs/python.md)."""

import os
from typing import Any, Optional, Union

#: A scenario: None (the paper scenario), a dict of scenario JSON, RON or JSON text (a str with
#: a newline, or starting with "(", "{" or "//"), or a path to a .ron / .json file.
Scenario = Union[None, dict[str, Any], str, "os.PathLike[str]"]
#: A plan: a dict of plan JSON (as returned by plan), JSON text, or a path to a plan file.
Plan = Union[dict[str, Any], str, "os.PathLike[str]"]

PAPER_SCENARIO: str
__version__: str

class DatamuleError(ValueError):
    """Bad input: the message is the Rust error's, with its causes."""

def plan(
    scenario: Scenario = None,
    k: int = 3,
    preset: Optional[str] = None,
    seed: Optional[int] = None,
) -> dict[str, Any]:
    """Plans the scenario with k agents; the plan JSON as Python data."""

def verify(plan: Plan, scenario: Scenario = None) -> list[str]:
    """The violations of Definition 1 (empty: the plan is viable)."""

def replan(
    plan: Plan,
    at: float,
    lost: list[int] = ...,
    late: dict[int, float] | None = None,
    added: list[dict[str, Any]] | None = None,
    removed: list[str] = ...,
    preset: str | None = None,
) -> dict[str, Any]:
    """Replan ``plan`` at time ``at``: robots (numbered from 1) lost or late, sensors added or removed.

    The result is a version 2 plan whose ``replan`` section lists the restarts (0-based agent
    indices), the lost robots and the data lost with them.
    """

def simulate(
    plan: Plan,
    runs: int = 200,
    start_delay: float = 0.0,
    speed_error: float = 0.0,
    node_speed_error: float = 0.0,
    policy: str = "open",
    seed: int = 0,
) -> dict[str, Any]:
    """Monte Carlo execution of a plan: the summary (runs_all_data, visits_short, mission_time, ...).

    ``speed_error`` and ``node_speed_error`` are percentages; ``policy`` is ``"open"``,
    ``"reactive"`` or ``"resync"``.
    """

def export(
    plan: Plan,
    format: str,
    stem: str = "plan",
    origin: tuple[float, float] | None = None,
    altitude: float = 30.0,
    dt: float = 0.5,
) -> dict[str, bytes]:
    """The files of ``datamule export --format FORMAT``: file name to contents.

    ``format`` is ``"qgc-plan"``, ``"waypoints"``, ``"mcap"`` or ``"csv"``; ``origin`` is the
    ``(lat, lon)`` of the field's corner for plans without a geographic reference.
    """

def generate(
    nodes: int = 40,
    obstacles: int = 15,
    start_nodes: int = 5,
    seed: int = 0,
    field: float = 200.0,
    top_priority_nodes: Optional[int] = None,
) -> dict[str, Any]:
    """A random valid scenario (scenario JSON as Python data)."""

def load_scenario(path: Union[str, "os.PathLike[str]"]) -> dict[str, Any]:
    """Reads and validates a scenario file (RON or JSON); scenario JSON as Python data."""
