"""`powderbench part-mesh`: a part's STL checked (surface.py) and its cavity meshed
(mesh.py) at a level, into results/part-<name>/mesh/<level>/ with mesh.json (the checks'
figures and checkMesh's quality) and case.foam for ParaView. Every refusal comes before
any OpenFOAM utility runs."""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

from ..paths import RESULTS
from .levels import PART_LEVELS_M, cell_size_m
from .mesh import mesh_part
from .surface import check_thickness, load_part


def parse_outlet(text: str) -> str | tuple:
    """--outlet: a solid's name, or a box x0,y0,z0,x1,y1,z1 in the part's units."""
    parts = text.split(",")
    if len(parts) == 6:
        try:
            v = [float(x) for x in parts]
        except ValueError:
            return text
        return tuple(v[:3]), tuple(v[3:])
    return text


def mesh_dir(name: str, level: str, root: Path = RESULTS) -> Path:
    return root / f"part-{name}" / "mesh" / level


def check_and_mesh(stl: Path, units: str, outlet: str, level: str, root: Path = RESULTS) -> dict:
    """The part's figures and mesh quality (raises surface.PartRefusal before any mesh)."""
    cell = cell_size_m(level)
    part = load_part(stl, units, parse_outlet(outlet))
    thin = check_thickness(part, level, cell, PART_LEVELS_M)
    out = mesh_dir(part.name, level, root)
    digest = hashlib.sha256(Path(stl).read_bytes() + f"{units} {outlet}".encode()).hexdigest()[:16]
    done = _meshed(out, digest)
    if done:
        return done
    quality = mesh_part(out, part, cell)
    (out / "case.foam").touch()
    lo, hi = part.bounds_m()
    record = {"part": str(stl), "stl_sha256": digest, "units": units, "outlet": part.outlet, "level": level,
              "cell_size_m": cell, "bounds_m": [lo.tolist(), hi.tolist()],
              "volume_m3": part.volume_m3(), "thinnest_m": thin,
              "cells_across_thinnest": thin / cell, "mesh": quality.as_dict()}
    (out / "mesh.json").write_text(json.dumps(record, indent=1) + "\n")
    record["directory"] = str(out)
    return record


def _meshed(out: Path, digest: str) -> dict | None:
    """The record of a mesh already made from the same STL, units and outlet."""
    try:
        record = json.loads((out / "mesh.json").read_text())
    except (FileNotFoundError, ValueError):
        return None
    if record.get("stl_sha256") != digest or not (out / "constant" / "polyMesh" / "owner").exists():
        return None
    record["directory"] = str(out)
    return record
