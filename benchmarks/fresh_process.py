"""The environment of the fresh `cablebot` processes the benchmarks time: Python's defaults, as on a user's machine.

Python keeps each module's compiled bytecode beside it (`__pycache__/*.pyc`) and reads it at the next start. An
environment with PYTHONDONTWRITEBYTECODE set never writes it, so that every start compiles the package's hundred
modules from source again (about 0.15 s here): not what a user's second run pays. The benchmarks therefore time
fresh processes without that variable, and say so; `remove_package_bytecode` gives the first start after an
install, which has none.
"""

from __future__ import annotations

import os
from pathlib import Path

BYTECODE_SWITCH = "PYTHONDONTWRITEBYTECODE"
PACKAGE = Path(__file__).resolve().parents[1] / "cablebot_cli"


def user_environment() -> dict[str, str]:
    """This process's environment without PYTHONDONTWRITEBYTECODE: the child writes and reads the bytecode."""
    return {name: value for name, value in os.environ.items() if name != BYTECODE_SWITCH}


def without_bytecode_environment() -> dict[str, str]:
    """This process's environment with PYTHONDONTWRITEBYTECODE=1 (use after `remove_package_bytecode`)."""
    return {**os.environ, BYTECODE_SWITCH: "1"}


def remove_package_bytecode() -> None:
    """Delete the package's cached bytecode, as after an install: the next start compiles its modules from source."""
    for path in PACKAGE.rglob("__pycache__/*.pyc"):
        path.unlink(missing_ok=True)


def bytecode_note() -> str:
    """A line for the benchmark's output on how its fresh processes treat the bytecode."""
    if os.environ.get(BYTECODE_SWITCH):
        return (f"fresh processes run without this environment's {BYTECODE_SWITCH}=1, as on a user's machine "
                "(Python keeps the package's bytecode from the first start)")
    return "fresh processes run with Python's bytecode caching, as this environment has it"
