import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def oqbench():
    exe = pathlib.Path(os.environ.get("OQBENCH_BIN", ROOT / "build" / "release" / "oqbench"))
    if not exe.exists():
        pytest.fail(f"{exe} not built: run scripts/bootstrap.sh first")
    return exe


@pytest.fixture
def run(oqbench, tmp_path):
    """Runs oqbench with arguments; returns the CompletedProcess."""

    def _run(*args, timeout=600):
        return subprocess.run([str(oqbench), *map(str, args)], cwd=tmp_path, capture_output=True,
                              text=True, timeout=timeout, stdin=subprocess.DEVNULL)

    return _run
