"""The input manifest: what a run's solver read and which solver read it (run.json `inputs`).

A run is current while the inputs the project writes for its solver are byte-for-byte what
the code checked out now writes, and the solver is the same (notes/design.md, "Measurements
outlive the machine"). The manifest holds:
- `files`: {path relative to the run folder: content hash} of every file the project writes
  or copies for the solver and its utilities (what the utilities derive is not an input);
- `commands`: every command line, with its -var values and rank count, as the run launched
  them (executables by name, never by absolute path);
- `derived`: values Python decided mid-run from a utility's or a first phase's output (the
  fill height from the mesh, the DEM's inserted count), so that the inputs can be written
  again without running anything;
- `solver`: the Debian package versions and, for project-built code, a hash of the C++
  sources of the solver and of each library the case loads, over their content with
  comments and whitespace left out, independent of the files' paths;
- `reader`: the version of the engine's reader that turned solver output into
  timeseries.csv.
"""
from __future__ import annotations

import hashlib
import re
import shlex
from pathlib import Path

#: run.json key of the manifest
KEY = "inputs"
_CPP_SUFFIXES = (".C", ".H")


def content_hash(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()[:16]


def folder_files(folder: Path) -> dict[str, str]:
    """{relative path: content hash} of every file below `folder`, sorted by path."""
    folder = Path(folder)
    return {p.relative_to(folder).as_posix(): content_hash(p.read_bytes())
            for p in sorted(folder.rglob("*")) if p.is_file()}


def command_text(cmd: list[str]) -> str:
    """A command line as the manifest keeps it: executables by their name, not their path
    (a checkout in another folder, or another machine, runs the same solver), and without
    what changes how a process is launched but not what it computes (stdbuf's line
    buffering, mpirun's --allow-run-as-root)."""
    out, skip = [], 0
    for c in cmd:
        if skip:
            skip -= 1
            continue
        name = Path(c).name if c.startswith("/") else c
        if name == "stdbuf":
            skip = 2            # -oL -eL
            continue
        if name in _LAUNCH_ONLY:
            continue
        out.append(name)
    return shlex.join(out)


#: launch flags that decide nothing of a result
_LAUNCH_ONLY = ("--allow-run-as-root",)

# C and C++ text: string and character literals are kept whole, so a "//" inside a string is
# not taken for a comment
_CPP_TOKENS = re.compile(r'"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'|//[^\n]*|/\*.*?\*/',
                         re.S)


def cpp_without_comments(text: str) -> str:
    """C++ source with comments removed and all whitespace collapsed: what the compiler
    reads, give or take formatting."""
    def keep(m: re.Match) -> str:
        s = m.group(0)
        return " " if s.startswith("/") else s
    return " ".join(_CPP_TOKENS.sub(keep, text).split())


def shell_without_comments(text: str) -> str:
    """A shell script's commands: comment lines and blank lines dropped, whitespace collapsed."""
    lines = (line.strip() for line in text.splitlines())
    return "\n".join(" ".join(line.split()) for line in lines if line and not line.startswith("#"))


def source_tree_hash(tree: Path) -> str:
    """A hash of the C++ sources (.C, .H) and Make/options below `tree`, each with comments
    and whitespace left out, taken as a sorted set: moving or renaming a file within the
    tree changes nothing, and Make/files (the list of paths) is left out for that reason."""
    tree = Path(tree)
    parts = []
    for p in sorted(tree.rglob("*")):
        if not p.is_file() or "lnInclude" in p.parts or any(s.startswith("linux64") for s in p.parts):
            continue
        if p.suffix in _CPP_SUFFIXES or (p.name == "options" and p.parent.name == "Make"):
            parts.append(content_hash(cpp_without_comments(p.read_text(errors="replace")).encode()))
    return content_hash("\n".join(sorted(parts)).encode())


def build(files: dict[str, str], commands: list[str], derived: dict, solver: dict,
          reader: int, scene) -> dict:
    """The manifest; `scene` (the validated scene the inputs were written from) is kept so
    that a study's variant can be written again without the study, and is not compared."""
    return {"files": dict(sorted(files.items())), "commands": list(commands),
            "derived": dict(derived), "solver": solver, "reader": int(reader),
            "scene": scene.model_dump(mode="json", exclude_none=True)}


def difference(old: dict, new: dict) -> str:
    """'' when the two manifests agree, else the first thing that differs, named: the input
    file, the command line, the derived value, the package, the source tree or the reader."""
    of, nf = old.get("files", {}), new.get("files", {})
    for name in sorted(set(of) | set(nf)):
        if name not in nf:
            return f"input file {name} is no longer written"
        if name not in of:
            return f"input file {name} is new"
        if of[name] != nf[name]:
            return f"input file {name} changed (hash {of[name]}; now {nf[name]})"
    oc, nc = old.get("commands", []), new.get("commands", [])
    for i in range(max(len(oc), len(nc))):
        a = oc[i] if i < len(oc) else None
        b = nc[i] if i < len(nc) else None
        if a != b:
            return f"command line {i + 1} changed: {a!r}; now {b!r}"
    od, nd = old.get("derived", {}), new.get("derived", {})
    if od != nd:
        key = next(k for k in sorted(set(od) | set(nd)) if od.get(k) != nd.get(k))
        return f"derived value {key} changed: {od.get(key)!r}; now {nd.get(key)!r}"
    for part in ("packages", "sources"):
        o, n = old.get("solver", {}).get(part, {}), new.get("solver", {}).get(part, {})
        for name in sorted(set(o) | set(n)):
            if o.get(name) != n.get(name):
                what = "Debian package" if part == "packages" else "project-built solver code"
                return f"{what} {name}: {o.get(name)!r} at the run; now {n.get(name)!r}"
    if old.get("reader") != new.get("reader"):
        return f"reader version {old.get('reader')} at the run; now {new.get('reader')}"
    return ""
