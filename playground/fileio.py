"""Files: the one atomic write and the one YAML reader/writer of the package.

Every file the project writes (scenes, sweep results, trajectories, figures) goes through
:func:`atomic_write`, so a crash leaves the old file or the new one, whole. YAML is read and written with
ruamel's round-trip mode, which keeps the user's comments and key order and gives line numbers for errors.
"""

from __future__ import annotations

import copy
import io
import json
import os
import tempfile
from pathlib import Path
from typing import Any

from ruamel.yaml import YAML
from ruamel.yaml.error import MarkedYAMLError, YAMLError

from .specs import SceneError


def atomic_write(path: str | Path, data: str | bytes) -> None:
    """Write ``data`` (text as UTF-8, or bytes) to ``path`` through a temporary file in the same folder (flush,
    fsync, rename): a crash at any point leaves either the old file or the new one, whole, and no temporary
    file."""
    path = Path(path)
    mode = path.stat().st_mode & 0o777 if path.exists() else 0o644
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data.encode("utf-8") if isinstance(data, str) else data)
            f.flush()
            os.fsync(f.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    try:  # make the rename itself durable (best effort: not every file system allows it)
        dfd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)
    except OSError:
        pass


def yaml_rt() -> YAML:
    """The round-trip YAML reader/writer: keeps comments and key order."""
    y = YAML(typ="rt")
    y.preserve_quotes = True
    y.indent(mapping=2, sequence=4, offset=2)
    y.width = 120
    return y


_PARSED: dict[str, Any] = {}  # YAML text -> its round-trip mapping (a sweep loads one file once per seed)
_PARSED_MAX = 64
#: from this many characters on (an imported map), a deep copy of the round-trip mapping costs more than parsing
#: again, so :func:`parse_yaml` does not cache it; :func:`plain_mapping` keeps a plain copy instead
LARGE_TEXT = 50_000
_PLAIN: dict[str, str] = {}  # large YAML texts -> their mappings as JSON text, least recently used first
_PLAIN_MAX = 8  # a sweep over several imported maps (or one map and several robots) interleaves their jobs


def parse_yaml(text: str, file: str | Path | None = None) -> Any:
    """The round-trip mapping of YAML text. The same (not large) text again gets a deep copy of the first parse
    (line numbers and comments included), several times cheaper than ruamel's parser; the caller may change what
    it gets."""
    hit = _PARSED.get(text)
    if hit is not None:
        return copy.deepcopy(hit)
    try:
        data = yaml_rt().load(io.StringIO(text))
    except MarkedYAMLError as e:
        line = e.problem_mark.line + 1 if e.problem_mark is not None else None
        raise SceneError(file, "", f"not valid YAML: {e.problem or e.context}", line) from None
    except YAMLError as e:
        raise SceneError(file, "", f"not valid YAML: {e}") from None
    if len(text) < LARGE_TEXT:
        if len(_PARSED) >= _PARSED_MAX:
            _PARSED.clear()
        _PARSED[text] = copy.deepcopy(data)
    return data


def plain_mapping(text: str, file: str | Path | None = None) -> Any:
    """The mapping of YAML text as plain dicts and lists (no line numbers, no comments), parsed once per
    process and copied cheaply after: for overriding a large scene file (an imported map) in every job of a
    sweep, where ruamel's round-trip parse takes seconds."""
    plain = _PLAIN.pop(text, None)
    if plain is None:
        plain = json.dumps(parse_yaml(text, file))
        while len(_PLAIN) >= _PLAIN_MAX:  # the least recently used goes
            _PLAIN.pop(next(iter(_PLAIN)))
    _PLAIN[text] = plain  # (re)inserted last: the most recently used
    return json.loads(plain)


def read_scene_mapping(path: str | Path) -> Any:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SceneError(path, "", "file not found") from None
    except (OSError, UnicodeDecodeError) as e:
        raise SceneError(path, "", f"cannot read the file ({e})") from None
    return parse_yaml(text, path)


def dump_yaml(data: Any) -> str:
    """YAML text of a mapping (a round-trip mapping keeps its comments, flow style and key order)."""
    buf = io.StringIO()
    yaml_rt().dump(data, buf)
    return buf.getvalue()
