"""Shared fixtures: the repository, and the ``varmass`` command line built from it
(the Python results are compared with the command line's to the last digit)."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

REPOSITORY = Path(__file__).resolve().parents[3]
EXAMPLES = REPOSITORY / "examples"


def _cargo_target() -> Path:
    metadata = subprocess.run(
        ["cargo", "metadata", "--format-version", "1", "--no-deps"],
        cwd=REPOSITORY,
        check=True,
        capture_output=True,
        text=True,
    )
    return Path(json.loads(metadata.stdout)["target_directory"])


@pytest.fixture(scope="session")
def cli() -> Path:
    """The ``varmass`` binary (``VARMASS_CLI``, else built with cargo in release)."""
    given = os.environ.get("VARMASS_CLI")
    if given:
        return Path(given)
    subprocess.run(
        ["cargo", "build", "--release", "-p", "varmass-cli", "--quiet"],
        cwd=REPOSITORY,
        check=True,
    )
    return _cargo_target() / "release" / "varmass"


def run_cli(cli: Path, *args: str, cwd: Path = REPOSITORY) -> subprocess.CompletedProcess:
    """Runs the command line and returns the finished process (text)."""
    return subprocess.run([str(cli), *args], cwd=cwd, capture_output=True, text=True)
