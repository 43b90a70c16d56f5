"""``playground generate --seed N --count K``: write seeded scenes of the suite's families.

The families and the draw of their parameters are in :mod:`.families`, the pieces and the file text in
:mod:`.blocks`, the hand-picked suite in :mod:`.suite`. The same seed gives the same files, byte for byte,
and a scene that does not validate is never written.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path
from typing import Any

from .blocks import write_scenes
from .families import FAMILIES, generate


def add_parser(sub: Any) -> None:
    parser = sub.add_parser(
        "generate",
        help="write seeded scenes of the suite's families (corridors, gaps, low boxes, overhangs, clutter, dead ends)",
    )
    parser.add_argument("--seed", type=int, required=True, help="random seed: the same seed gives the same files")
    parser.add_argument("--count", type=int, required=True, help="how many scenes")
    parser.add_argument("--out", default="scenes/generated", help="output folder (default: scenes/generated)")
    parser.add_argument(
        "--family",
        action="append",
        default=None,
        choices=sorted(FAMILIES),
        help="only these families (repeatable; default: all, in turn)",
    )
    parser.set_defaults(func=cmd_generate)


def cmd_generate(args: argparse.Namespace) -> int:
    if args.count < 1:
        print(f"error: --count: expected at least 1, got {args.count}", file=sys.stderr)
        return 2
    paths = write_scenes(generate(args.seed, args.count, args.family), Path(args.out))
    counts = Counter(path.stem.split("_", 3)[-1] for path in paths)
    print(f"wrote {len(paths)} scenes to {args.out} ({', '.join(f'{k} {v}' for k, v in counts.items())})")
    return 0
