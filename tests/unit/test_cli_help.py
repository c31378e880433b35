"""Golden test of the command line's help: `powderbench --help` and every subcommand's
`--help` against tests/fixtures/cli_help/<subcommand>.txt (powderbench.txt for the top
level), with the terminal width pinned so that argparse wraps the same everywhere.

A change to an option, a default or a help text shows here as a diff. When the change is
intended, regenerate the files and commit them with it:

    PB_UPDATE_GOLDEN=1 pytest tests/unit/test_cli_help.py
"""
from __future__ import annotations

import argparse
import difflib
import os
import subprocess
import sys
from pathlib import Path

import pytest

from powderbench.cli import build_parser, main

REPO = Path(__file__).resolve().parents[2]
GOLDEN = REPO / "tests" / "fixtures" / "cli_help"
UPDATE = os.environ.get("PB_UPDATE_GOLDEN") == "1"
REGENERATE = "PB_UPDATE_GOLDEN=1 pytest tests/unit/test_cli_help.py"
#: what argparse's wrapping and colouring read from the environment
HELP_ENV = {"COLUMNS": "100", "LINES": "50", "NO_COLOR": "1", "PYTHON_COLORS": "0"}


def subcommands() -> list[str]:
    actions = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return list(actions[0].choices)


def help_text(argv: list[str], capsys) -> str:
    with pytest.raises(SystemExit) as stop:
        main([*argv, "--help"])
    assert stop.value.code == 0
    return capsys.readouterr().out


def check(name: str, text: str) -> None:
    path = GOLDEN / f"{name}.txt"
    if UPDATE:
        GOLDEN.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        return
    shown = "powderbench" + ("" if name == "powderbench" else f" {name}") + " --help"
    if not path.exists():
        pytest.fail(f"no golden help for `{shown}` ({path.relative_to(REPO)}); "
                    f"write it with: {REGENERATE}")
    want = path.read_text()
    if text != want:
        diff = "".join(difflib.unified_diff(want.splitlines(True), text.splitlines(True),
                                            str(path.relative_to(REPO)), "now"))
        pytest.fail(f"`{shown}` differs from {path.relative_to(REPO)}:\n{diff}\n"
                    f"if the change is intended, regenerate the files with: {REGENERATE} "
                    "(and commit them)")


@pytest.fixture
def pinned(monkeypatch):
    for key, value in HELP_ENV.items():
        monkeypatch.setenv(key, value)


def test_top_level_help(pinned, capsys):
    check("powderbench", help_text([], capsys))


@pytest.mark.parametrize("command", subcommands())
def test_subcommand_help(command, pinned, capsys):
    check(command, help_text([command], capsys))


def test_every_golden_file_is_a_subcommand():
    """A subcommand removed or renamed leaves no stale golden behind."""
    names = {"powderbench", *subcommands()}
    if UPDATE:
        for path in GOLDEN.glob("*.txt"):
            if path.stem not in names:
                path.unlink()
    stale = sorted(p.name for p in GOLDEN.glob("*.txt") if p.stem not in names)
    assert not stale, f"golden help of no subcommand: {stale}; remove them with: {REGENERATE}"


def test_the_installed_entry_point_prints_the_same_help():
    """`python -m powderbench.cli --help` (what the Slurm tasks and tests run) in a child
    process prints the top-level golden too."""
    proc = subprocess.run([sys.executable, "-m", "powderbench.cli", "--help"], cwd=REPO,
                          env={**os.environ, **HELP_ENV}, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    if not UPDATE:
        check("powderbench", proc.stdout)
