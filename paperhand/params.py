"""The base of every parameter model in paperhand (primitives, conditions, worlds), and the
name types whose values the task language checks against the task (points, colours)."""

from collections.abc import Callable, Iterator
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, ValidationInfo, WithJsonSchema
from pydantic_core import PydanticCustomError

from paperhand.names import did_you_mean

POINT_KIND = "x-paperhand-names"
"""JSON Schema key saying what a string names: ``point``, ``marked-point`` or ``colour``."""


class Params(BaseModel):
    """Unknown keys are errors and values are immutable once validated."""

    model_config = ConfigDict(extra="forbid", frozen=True)


def _check_name(kind: str, context_key: str) -> Callable[[str, ValidationInfo], str]:
    def check(value: str, info: ValidationInfo) -> str:
        known = (info.context or {}).get(context_key)
        if known is not None and value not in known:
            raise PydanticCustomError(
                f"unknown_{kind}",
                "unknown {kind} '{value}'; {hint}",
                {"kind": kind, "value": value, "hint": did_you_mean(value, known)},
            )
        return value

    return check


def _check_marked(value: str, info: ValidationInfo) -> str:
    context = info.context or {}
    markers, points = context.get("markers"), context.get("points")
    if markers is not None and value not in markers and (points is None or value in points):
        raise PydanticCustomError(
            "unmarked_point",
            "point '{value}' carries no marker, so the camera cannot see it; {hint}",
            {"value": value, "hint": f"add `{value}: COLOUR` under sheet.markers"},
        )
    return value


def _names(kind: str) -> WithJsonSchema:
    return WithJsonSchema({"type": "string", POINT_KIND: kind})


PointName = Annotated[str, AfterValidator(_check_name("point", "points")), _names("point")]
"""A field naming a point of the sheet; checked against the task's sheet at validation."""

MarkedPoint = Annotated[
    str, AfterValidator(_check_name("point", "points")), AfterValidator(_check_marked),
    _names("marked-point"),
]
"""A point that a camera must find by its marker: it must also carry one in ``sheet.markers``."""

ColourName = Annotated[str, AfterValidator(_check_name("colour", "colours")), _names("colour")]
"""A field naming a marker colour; checked against the perception palette at validation."""


def names_points(schema: object) -> bool:
    """Whether a JSON Schema (of one field) holds names of points, alone or in a list."""
    if not isinstance(schema, dict):
        return False
    if schema.get(POINT_KIND) in ("point", "marked-point"):
        return True
    parts = [schema.get("items"), *schema.get("prefixItems", []), *schema.get("anyOf", [])]
    return any(names_points(part) for part in parts)


def point_fields(params: Params) -> Iterator[tuple[str, list[str]]]:
    """(field name, the point names it holds) for every field typed with :data:`PointName`
    or :data:`MarkedPoint`, alone or in a list."""
    schema = type(params).model_json_schema()
    for name, prop in schema.get("properties", {}).items():
        value = getattr(params, name, None)
        if value is not None and names_points(prop):
            yield name, [value] if isinstance(value, str) else [str(v) for v in value]
