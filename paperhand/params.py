"""The base of every parameter model in paperhand (primitives, conditions, worlds).

A field whose value names points of the task's sheet says so in its JSON schema:
``json_schema_extra={"kind": "point"}`` for one name, ``{"kind": "points"}`` for a list of
names (see :func:`point_fields`), so that whoever holds the sheet (the task validator, a world)
can check the names instead of failing later on an unknown one.
"""

from collections.abc import Iterator

from pydantic import BaseModel, ConfigDict

POINT_KINDS = ("point", "points")


class Params(BaseModel):
    """Unknown keys are errors and values are immutable once validated."""

    model_config = ConfigDict(extra="forbid", frozen=True)


def point_fields(params: Params) -> Iterator[tuple[str, list[str]]]:
    """(field name, the point names it holds) for every field of kind point or points."""
    for name, info in type(params).model_fields.items():
        extra = info.json_schema_extra
        if isinstance(extra, dict) and extra.get("kind") in POINT_KINDS:
            value = getattr(params, name)
            if value is not None:
                yield name, [value] if extra["kind"] == "point" else [str(v) for v in value]
