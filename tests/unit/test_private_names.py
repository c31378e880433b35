"""No package of powderbench imports another package's private names:
a side runner (part/, calibration/, a study) uses an engine's public interface, so that an
engine's internals can change without reaching into the code that leans on them."""
from __future__ import annotations

import ast
import sys
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "powderbench"


def _owner(module: tuple[str, ...]) -> str:
    """The package (first folder below powderbench/) a dotted module belongs to; a
    top-level module is its own owner."""
    return module[0] if module else ""


def _violations() -> list[str]:
    out = []
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE).with_suffix("").parts
        here = parts[:-1] if parts[-1] != "__init__" else parts[:-1]
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            if not isinstance(node, ast.ImportFrom):
                continue
            if node.level:
                base = here[:len(here) - (node.level - 1)] if node.level > 1 else here
                target = base + tuple((node.module or "").split(".")) if node.module else base
            elif (node.module or "").startswith("powderbench."):
                target = tuple(node.module.split(".")[1:])
            else:
                continue
            target = tuple(t for t in target if t)
            if _owner(target) == _owner(parts[:-1] if len(parts) > 1 else ()):
                continue
            for alias in node.names:
                if alias.name.startswith("_") and not alias.name.startswith("__"):
                    out.append(f"{path.relative_to(PACKAGE.parent)}:{node.lineno}: imports "
                               f"{alias.name} from {'.'.join(target)}")
    return out


def test_no_package_imports_another_packages_private_names():
    found = _violations()
    assert not found, "private names imported across packages:\n" + "\n".join(found)


def test_the_check_sees_a_private_import(tmp_path, monkeypatch):
    """The walk itself: a module importing an engine's private name is caught."""
    fake = tmp_path / "powderbench"
    (fake / "part").mkdir(parents=True)
    (fake / "dem").mkdir()
    (fake / "part" / "x.py").write_text("from ..dem.runner import _secret, public\n")
    (fake / "dem" / "runner.py").write_text("from .plan import _ok\n")
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", fake)
    assert _violations() == ["powderbench/part/x.py:1: imports _secret from dem.runner"]
