"""Pydantic models of the task language's constructs, one per construct.

They check the *shape* of each mapping (keys, types, units, ranges). Names that need context
(primitives, macros, points, colours, worlds) are resolved by :mod:`paperhand.tasks.expand`,
which validates each node with these models and turns errors into diagnostics.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, PositiveFloat, PositiveInt, model_validator

from paperhand.params import Params

TASK_SCHEMA = "paperhand/task@1"
LIBRARY_SCHEMA = "paperhand/library@1"

ParamType = Literal["point", "number", "integer", "boolean", "string", "colour"]


class WorldRef(Params):
    name: str = Field(description="a registered world, e.g. card-stack or origami-table")
    with_: dict[str, Any] = Field(default_factory=dict, alias="with")


class SheetModel(Params):
    size_mm: tuple[PositiveFloat, PositiveFloat] = Field(description="width and height in mm")
    corners: dict[str, Any] = Field(default_factory=dict, description="alias of points")
    points: dict[str, Any] = Field(
        default_factory=dict,
        description="named points: [x, y] in mm, {midpoint: [P, Q]} or {between: [P, Q], t: 0.25}",
    )
    markers: dict[str, str] = Field(default_factory=dict, description="point name -> colour")
    thickness_mm: PositiveFloat = 0.1
    mass_g: PositiveFloat | None = None


class StackModel(Params):
    size_mm: tuple[PositiveFloat, PositiveFloat] = Field(description="card width, height in mm")
    count: PositiveInt = Field(description="number of cards in the stack")
    thickness_mm: PositiveFloat = 0.2
    mass_g: PositiveFloat = 1.5


class ParamDecl(Params):
    type: ParamType
    default: Any = None
    doc: str = ""


class MacroModel(Params):
    doc: str = ""
    params: dict[str, ParamDecl] = Field(default_factory=dict)
    steps: list[Any] = Field(min_length=1)


class TaskModel(Params):
    schema_: Literal["paperhand/task@1"] = Field(alias="schema")
    name: str = Field(pattern=r"^[a-z0-9][a-z0-9_-]*$", description="lower-case, dashes")
    description: str = ""
    robot: str
    world: WorldRef
    sheet: dict[str, Any] | None = Field(default=None, description="the sheet (see SheetModel)")
    stack: dict[str, Any] | None = Field(default=None, description="the stack (see StackModel)")
    params: dict[str, Any] = Field(default_factory=dict, description="name -> ParamDecl")
    include: list[str] = Field(default_factory=list)
    macros: dict[str, Any] = Field(default_factory=dict)
    steps: list[Any] = Field(min_length=1)
    success: list[Any] = Field(default_factory=list)
    timeout_s: PositiveFloat = 60.0

    @model_validator(mode="after")
    def _one_workpiece(self) -> TaskModel:
        if (self.sheet is None) == (self.stack is None):
            raise ValueError("a task handles exactly one of `sheet:` or `stack:`")
        return self


class LibraryModel(Params):
    schema_: Literal["paperhand/library@1"] = Field(alias="schema")
    description: str = ""
    include: list[str] = Field(default_factory=list)
    macros: dict[str, Any] = Field(default_factory=dict)


class Decorations(Params):
    name: str | None = Field(default=None, description="label shown in tree views")
    expect: Any = Field(default=None, description="condition(s) that must hold afterwards")
    retry: int = Field(default=0, ge=0, le=1000, description="extra attempts after a failure")
    timeout_s: PositiveFloat | None = Field(default=None, description="bound in robot time")
    fallback: Any = Field(default=None, description="node(s) to run if this one fails")


class DoNode(Decorations):
    do: str = Field(description="a primitive or macro name")
    with_: dict[str, Any] = Field(default_factory=dict, alias="with")


class SequenceNode(Decorations):
    sequence: list[Any] = Field(min_length=1)


class SelectorNode(Decorations):
    fallback: list[Any] = Field(min_length=1, description="nodes tried in order")  # type: ignore[assignment]


class ParallelNode(Decorations):
    parallel: list[Any] = Field(min_length=1)
    policy: Literal["all", "one"] = "all"


class RepeatNode(Decorations):
    repeat: list[Any] = Field(min_length=1)
    until: Any = None
    count: PositiveInt | None = None
    max_iterations: PositiveInt = 1000

    @model_validator(mode="after")
    def _until_or_count(self) -> RepeatNode:
        if (self.until is None) == (self.count is None):
            raise ValueError("`repeat` needs exactly one of `until: CONDITION` or `count: N`")
        return self


class GuardNode(Decorations):
    guard: Any = Field(description="condition re-checked every tick")
    steps: list[Any] = Field(min_length=1)


class CheckNode(Decorations):
    check: Any = Field(description="a condition")


NODE_FORMS: dict[str, type[Params]] = {
    "do": DoNode,
    "sequence": SequenceNode,
    "parallel": ParallelNode,
    "repeat": RepeatNode,
    "guard": GuardNode,
    "check": CheckNode,
    "fallback": SelectorNode,
}
"""Form keys in order of precedence: ``fallback`` names a selector only when no other form
key is present; beside ``do`` or ``sequence`` it is the node's fallback."""
