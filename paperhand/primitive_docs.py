"""What ``paperhand primitives`` prints: every primitive and condition, with its parameters."""

from __future__ import annotations

from typing import Any, Literal, get_args, get_origin

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from paperhand.behaviours.registry import NodeSpec, specs
from paperhand.params import Params
from paperhand.robots.registry import ROBOTS
from paperhand.units import unit_of


def _type_name(annotation: Any) -> str:
    if get_origin(annotation) is Literal:
        return " | ".join(str(choice) for choice in get_args(annotation))
    text = getattr(annotation, "__name__", None) or str(annotation)
    return text.replace("typing.", "").replace("Annotated[str, AfterValidator", "str")


def describe(spec: NodeSpec) -> dict[str, Any]:
    return {"name": spec.name, "kind": spec.kind, "robots": list(spec.robots),
            "implemented_on": spec.implemented_on(ROBOTS),
            "summary": spec.summary, "primary": spec.primary, "params": describe_params(spec.params)}


def describe_params(model: type[Params]) -> list[dict[str, Any]]:
    """Each parameter of ``model``: name, type, unit, whether required, default, doc."""
    params = []
    for name, field in model.model_fields.items():
        required = field.is_required()
        params.append({
            "name": field.alias or name,
            "type": _type_name(field.annotation),
            "unit": unit_of(name, field.json_schema_extra),
            "required": required,
            "default": None if required else _plain(field.get_default(call_default_factory=True)),
            "doc": field.description or "",
        })
    return params


def _plain(value: Any) -> Any:
    if isinstance(value, tuple | list):
        return [_plain(v) for v in value]
    if isinstance(value, str | int | float | bool) or value is None:
        return value
    return str(value)


def describe_all() -> list[dict[str, Any]]:
    return [describe(s) for s in specs().values()]


def param_lines(params: list[dict[str, Any]]) -> list[str]:
    lines = []
    for p in params:
        unit = f" [{p['unit']}]" if p["unit"] else ""
        default = " (required)" if p["required"] else f" = {p['default']!r}"
        lines.append(f"{p['name']}: {p['type']}{unit}{default}"
                     + (f" — {p['doc']}" if p["doc"] else ""))
    return lines


def print_table(console: Console, only: str | None = None) -> None:
    """The primitives and conditions (or only the one named ``only``) as tables."""
    for kind in ("primitive", "condition"):
        table = Table(title=f"{kind}s", show_lines=True, expand=False)
        for column in ("name", "implemented on", "parameters", "what it does"):
            table.add_column(column, overflow="fold")
        for entry in describe_all():
            if entry["kind"] != kind or only not in (None, entry["name"]):
                continue
            lines = param_lines(entry["params"])
            robots = ", ".join(entry["implemented_on"]) or (
                f"none yet (declared for {', '.join(entry['robots']) or 'any'})")
            table.add_row(escape(entry["name"]), escape(robots),
                          escape("\n".join(lines)) or "—", escape(entry["summary"]))
        if table.row_count:
            console.print(table)
