"""The plain task graph: what expansion produces and the compiler consumes.

Macros, includes, parameters and named points are resolved; every node is typed, keeps the
source mark it came from and the name it will carry in the tree.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from paperhand.behaviours.registry import NodeSpec
from paperhand.params import Params
from paperhand.sheet import SheetSpec
from paperhand.tasks.diagnostics import Mark

ConditionKind = Literal["leaf", "not", "all", "any"]
NodeKind = Literal["step", "sequence", "selector", "parallel", "repeat", "guard", "check"]


@dataclass(frozen=True)
class ConditionIR:
    kind: ConditionKind
    name: str
    mark: Mark
    spec: NodeSpec | None = None
    params: Params | None = None
    children: tuple[ConditionIR, ...] = ()


@dataclass
class NodeIR:
    kind: NodeKind
    name: str
    mark: Mark
    children: list[NodeIR] = field(default_factory=list)
    spec: NodeSpec | None = None
    params: Params | None = None
    condition: ConditionIR | None = None
    policy: Literal["all", "one"] = "all"
    count: int | None = None
    max_iterations: int = 1000
    expect: list[ConditionIR] = field(default_factory=list)
    retry: int = 0
    timeout_s: float | None = None
    fallback: list[NodeIR] = field(default_factory=list)


@dataclass
class TaskGraph:
    """A validated, expanded task, ready to compile."""

    name: str
    source: str
    description: str
    robot: str
    world: str
    world_params: Params
    sheet: SheetSpec
    steps: list[NodeIR]
    success: list[ConditionIR]
    timeout_s: float
    params: dict[str, object]
