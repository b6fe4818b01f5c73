"""Shared fixtures: the repository, the built program, and a runner for it."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "workflow" / "scripts"))
# POLYSHEAR_PROGRAM names another build of the program (a private build directory)
PROGRAM = Path(os.environ.get("POLYSHEAR_PROGRAM", ROOT / "build" / "polyshear"))
PYTHON = "/usr/bin/python3"


@pytest.fixture(scope="session")
def polyshear():
    if not PROGRAM.exists():
        pytest.fail(f"{PROGRAM} is not built: run tools/setup.sh first")

    def run(*args, cwd=None, check=True):
        result = subprocess.run([str(PROGRAM), *map(str, args)], cwd=cwd, capture_output=True, text=True)
        if check and result.returncode != 0:
            raise AssertionError(f"polyshear {' '.join(map(str, args))} failed:\n{result.stderr}")
        return result

    return run


def run_snakemake(*args, cwd=ROOT):
    return subprocess.run(["snakemake", *map(str, args)], cwd=cwd, capture_output=True, text=True)
