"""``--set FIELD.PATH=VALUE`` overrides, applied to a parsed scene mapping before it is validated."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

from ruamel.yaml.error import YAMLError

from ..fileio import yaml_rt
from ..specs import SceneError
from .fields import show


def apply_overrides(raw: Any, overrides: list[str], file: str | Path | None = None) -> None:
    """Set fields by path in a parsed mapping: ``controller.d_s=0.3``, ``obstacles.obstacle_1.x=2``,
    ``sensors.0.noise_std=0.01``. Values are read as YAML scalars (numbers, true/false, text)."""
    for item in overrides:
        if "=" not in item:
            raise SceneError(file, f"--set {item}", "expected --set FIELD.PATH=VALUE, e.g. controller.d_s=0.3")
        key, text = item.split("=", 1)
        parts = key.strip().split(".")
        if not key.strip() or any(not p.strip() for p in parts):
            raise SceneError(
                file,
                f"--set {item}",
                "expected a field path such as controller.d_s or obstacles.obstacle_1.x before '='",
            )
        parts = [p.strip() for p in parts]
        try:
            value = yaml_rt().load(io.StringIO(text.strip() or "null"))
        except YAMLError as e:
            problem = getattr(e, "problem", None) or str(e).splitlines()[0]
            raise SceneError(
                file,
                key.strip(),
                f"expected a YAML value (a number, true/false, a text, a flow list "
                f"or mapping), got {text.strip()!r} ({problem})",
            ) from None
        node = raw
        if node is None:
            raise SceneError(file, key.strip(), "cannot set a field: the file is empty")
        for i, part in enumerate(parts):
            last = i == len(parts) - 1
            where = ".".join(parts[: i + 1])
            if isinstance(node, list):
                idx = _list_index(node, part)
                if idx is None:
                    names = [str(x["name"]) for x in node if isinstance(x, dict) and "name" in x]
                    choices = f"an index 0..{len(node) - 1}" if node else "nothing (the list is empty)"
                    if names:
                        choices += " or a name (" + ", ".join(names) + ")"
                    raise SceneError(file, where, f"expected {choices}, got {part!r}")
                if last:
                    node[idx] = value
                else:
                    node = node[idx]
            elif isinstance(node, dict):
                if last:
                    node[part] = value
                else:
                    if part not in node or node[part] is None:
                        node[part] = {}
                    node = node[part]
            else:
                parent = ".".join(parts[:i]) or "(top level)"
                raise SceneError(file, where, f"expected {parent} to be a mapping or a list, but it is {show(node)}")


def _list_index(lst: list, part: str) -> int | None:
    if part.lstrip("-").isdigit():
        i = int(part)
        return i if -len(lst) <= i < len(lst) else None
    for i, item in enumerate(lst):
        if isinstance(item, dict) and item.get("name") == part:
            return i
    return None
