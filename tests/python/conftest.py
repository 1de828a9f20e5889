"""Shared fixtures: the `goma` CLI binary (for parity with the Python API) and test data."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def goma_bin() -> Path:
    """The `goma` binary: $GOMA_BIN, else a built one in target/, else built now."""
    given = os.environ.get("GOMA_BIN")
    if given:
        return Path(given)
    for profile in ("debug", "release"):
        p = ROOT / "target" / profile / "goma"
        if p.is_file():
            return p
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("no goma binary and no cargo to build one")
    subprocess.run([cargo, "build", "-q", "-p", "goma-cli"], cwd=ROOT, check=True)
    return ROOT / "target" / "debug" / "goma"
