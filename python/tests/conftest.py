"""Shared fixtures: the repository's models and `chassis simulate`'s CSV."""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
from pathlib import Path
from typing import Callable, Dict, List, Tuple

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "models"


def chassis_command() -> List[str]:
    """The `chassis` binary: `$CHASSIS_BIN`, else the one cargo built
    (release, then debug), else `cargo run`."""
    given = os.environ.get("CHASSIS_BIN")
    if given:
        return [given]
    for profile in ("release", "debug"):
        binary = ROOT / "target" / profile / "chassis"
        if binary.exists():
            return [str(binary)]
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("no chassis binary and no cargo to build one")
    return [cargo, "run", "--quiet", "--manifest-path", str(ROOT / "Cargo.toml"), "-p", "chassis", "--"]


@pytest.fixture(scope="session")
def cli_csv(tmp_path_factory: pytest.TempPathFactory) -> Callable[..., Tuple[List[str], Dict[str, np.ndarray]]]:
    """`chassis simulate MODEL FLAGS --out FILE.csv`, read back as its
    header and its columns as float64 (the CSV's shortest round-trip numbers parse back to
    the same bits)."""
    command = chassis_command()
    folder = tmp_path_factory.mktemp("cli")
    count = [0]

    def simulate(model: str, *flags: str) -> Tuple[List[str], Dict[str, np.ndarray]]:
        count[0] += 1
        out = folder / f"run{count[0]}.csv"
        done = subprocess.run(
            [*command, "simulate", str(MODELS / model), *flags, "--out", str(out)],
            capture_output=True,
            text=True,
        )
        assert done.returncode == 0, done.stderr
        with open(out, newline="") as f:
            rows = list(csv.reader(f))
        header, body = rows[0], rows[1:]
        return header, {name: np.array([float(r[i]) for r in body]) for i, name in enumerate(header)}

    return simulate
