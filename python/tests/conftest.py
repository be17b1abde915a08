"""Shared fixtures: the CLI binary the Python package is compared with, and a small foam."""

import os
import subprocess
from pathlib import Path

import pytest

import froth

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def froth_bin():
    """The `froth` binary of this checkout (FROTH_BIN, or target/release/froth)."""
    path = Path(os.environ.get("FROTH_BIN", ROOT / "target" / "release" / "froth"))
    if not path.is_file():
        pytest.fail(f"{path} not found: run `cargo build --release --bin froth` (or set FROTH_BIN)")
    return path


def cli(froth_bin, *args, check=True):
    """Runs the CLI; returns the completed process (stdout and stderr as text)."""
    p = subprocess.run([str(froth_bin), *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"froth {' '.join(map(str, args))} failed ({p.returncode}): {p.stderr}")
    return p


# A foam of 8×8 bubbles with a 4-bubble cavity, two shear cycles: 0.1 s a run.
SMALL = {
    "foam.bubbles_x": 8,
    "foam.bubbles_y": 8,
    "cavity.area_ratio": 4.0,
    "protocol.cycles": 2,
    "output.snapshot_every": 1,
}


@pytest.fixture
def small():
    c = froth.Config()
    c.update(SMALL)
    return c


def write_config(path, config):
    path.write_text(config.to_toml())
    return path
