"""What the command groups share: where refusals are printed, and the scenes a command
takes when none is named."""
from __future__ import annotations

import argparse
import sys

from ..scenes import shipped_scenes

def complain(text: str) -> None:
    """INVALID, REFUSED and ERROR lines go to stderr; results and tables to stdout."""
    print(text, file=sys.stderr)


def scene_args(names: list[str]) -> list[str]:
    return names or [p.stem for p in shipped_scenes()]


def scenes_argument(p: argparse.ArgumentParser, text: str = "scene files or shipped scene "
                                                               "names (default: all)") -> None:
    p.add_argument("scenes", nargs="*", help=text)
