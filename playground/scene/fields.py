"""Field checks for scene files: one :class:`Field` per key, its kind, default and an extra check.

Every failure is a :class:`~playground.specs.SceneError` naming the file, the line, the field path and what
was expected; values are shown as the user wrote them, never with ruamel's own type names.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..specs import SceneError


class Ctx:
    def __init__(self, file: str | Path | None):
        self.file = file

    def fail(self, path: str, message: str, node: Any = None, key: Any = None) -> None:
        raise SceneError(self.file, path, message, _line_of(node, key))


def _line_of(node: Any, key: Any) -> int | None:
    try:
        if key is not None and hasattr(node, "lc"):
            if isinstance(key, int):
                return node.lc.item(key)[0] + 1
            return node.lc.key(key)[0] + 1
        if hasattr(node, "lc"):
            return node.lc.line + 1
    except Exception:  # noqa: BLE001 - line numbers are a courtesy, never a failure
        return None
    return None


def join(path: str, key: str | int) -> str:
    if isinstance(key, int):
        return f"{path}[{key}]"
    return f"{path}.{key}" if path else str(key)


Check = Callable[[Any], str | None]


@dataclass(frozen=True)
class Field:
    """One field of a section: its kind, default (``REQUIRED`` if none) and an extra check."""

    kind: str  # number | int | str | bool
    default: Any = None
    check: Check | None = None
    required: bool = False


def positive(v: float) -> str | None:
    return None if v > 0 else f"expected a positive number, got {v:g}"


def non_negative(v: float) -> str | None:
    return None if v >= 0 else f"expected a number >= 0, got {v:g}"


def one_of(*choices: str) -> Check:
    def check(v: str) -> str | None:
        return None if v in choices else f"expected one of {', '.join(choices)}, got {v!r}"

    return check


def in_range(lo: float, hi: float) -> Check:
    def check(v: float) -> str | None:
        return None if lo <= v <= hi else f"expected a number in [{lo:g}, {hi:g}], got {v:g}"

    return check


def value(kind: str, v: Any, path: str, ctx: Ctx, node: Any, key: Any) -> Any:
    if kind == "number":
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            ctx.fail(path, f"expected a number, got {show(v)}", node, key)
        if not math.isfinite(float(v)):
            ctx.fail(path, f"expected a finite number, got {v}", node, key)
        return float(v)
    if kind == "int":
        if isinstance(v, bool) or not isinstance(v, int):
            ctx.fail(path, f"expected a whole number, got {show(v)}", node, key)
        return int(v)
    if kind == "str":
        if not isinstance(v, str) or not v.strip():
            ctx.fail(path, f"expected a non-empty text, got {show(v)}", node, key)
        return str(v)
    if kind == "bool":
        if not isinstance(v, bool):
            ctx.fail(path, f"expected true or false, got {show(v)}", node, key)
        return v
    raise AssertionError(kind)


def show(v: Any) -> str:
    """A value as the user wrote it: ``str 'abc'``, ``int 5``, ``a list`` (never ruamel's own type names)."""
    if v is None:
        return "nothing (null)"
    if isinstance(v, dict):
        return "a mapping"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, bool):
        return f"bool {'true' if v else 'false'}"
    if isinstance(v, str):
        return f"str {str(v)!r}"
    if isinstance(v, int):
        return f"int {int(v)}"
    if isinstance(v, float):
        return f"float {float(v)!r}"
    return f"{type(v).__name__} {v!r}"


def section(raw: Any, path: str, spec: dict[str, Field], ctx: Ctx, parent: Any = None, key: Any = None) -> dict:
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        ctx.fail(path, f"expected a mapping, got {show(raw)}", parent, key)
    out: dict[str, Any] = {}
    for k in raw:
        if k not in spec:
            known = ", ".join(spec)
            ctx.fail(join(path, str(k)), f"unknown field, expected one of: {known}", raw, k)
    for name, f in spec.items():
        p = join(path, name)
        if name not in raw or raw[name] is None:
            if f.required:
                ctx.fail(p, f"required field is missing (expected {_kind_text(f.kind)})", raw)
            out[name] = f.default
            continue
        v = value(f.kind, raw[name], p, ctx, raw, name)
        if f.check is not None:
            msg = f.check(v)
            if msg:
                ctx.fail(p, msg, raw, name)
        out[name] = v
    return out


def _kind_text(kind: str) -> str:
    return {"number": "a number", "int": "a whole number", "str": "a text", "bool": "true or false"}[kind]


def number_list(raw: Any, path: str, n: int, ctx: Ctx, parent: Any, key: Any, check: Check | None) -> tuple:
    if not isinstance(raw, list) or len(raw) != n:
        got = f"a list of {len(raw)}" if isinstance(raw, list) else show(raw)
        ctx.fail(path, f"expected a list of {n} numbers, got {got}", parent, key)
    vals = []
    for i, v in enumerate(raw):
        x = value("number", v, join(path, i), ctx, raw, i)
        if check is not None and (msg := check(x)):
            ctx.fail(join(path, i), msg, raw, i)
        vals.append(x)
    return tuple(vals)


# ----------------------------------------------------------------------------------------------
