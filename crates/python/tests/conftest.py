"""Fixtures of the judder Python tests: the CLI to compare with, small sweeps."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


def judder_binary() -> Path:
    """The CLI built from the same sources (JUDDER, else target/debug/judder)."""
    path = Path(os.environ.get("JUDDER", ROOT / "target" / "debug" / "judder"))
    if not path.exists():
        raise RuntimeError(f"{path} does not exist: build the CLI (cargo build -p judder) or set JUDDER")
    return path


class Cli:
    """Runs `judder ARGS…`; `json` parses stdout, `error` returns the one-line message."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def run(self, *args: str, cwd=None) -> subprocess.CompletedProcess:
        return subprocess.run([str(self.path), *map(str, args)], capture_output=True, text=True, cwd=cwd)

    def json(self, *args: str, cwd=None):
        done = self.run(*args, "--json", cwd=cwd)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout)

    def error(self, *args: str) -> str:
        done = self.run(*args)
        assert done.returncode == 2, (done.returncode, done.stderr)
        line = done.stderr.strip()
        assert line.startswith("judder: error: "), line
        return line[len("judder: error: ") :]


@pytest.fixture(scope="session")
def cli() -> Cli:
    return Cli(judder_binary())


#: A small sweep: 41 speeds × 3 hot-spot numbers around the paper's N = 10 band.
SMALL_SWEEP = {
    "name": "small",
    "speed_hz": {"from": 40.0, "to": 42.0, "step": 0.05},
    "hot_spots": {"from": 9, "to": 11},
    "rates": {"mode": "fixed", "alpha": 1.0, "beta": 1.0},
}

#: A small study: the same grid at two pad stiffnesses.
SMALL_STUDY = {
    "name": "small-study",
    "speed_hz": {"from": 40.0, "to": 42.0, "step": 0.1},
    "hot_spots": {"from": 9, "to": 10},
    "rates": {"mode": "fixed", "alpha": 1.0, "beta": 1.0},
    "vary": [{"param": "mechanical.ki", "from": 1.5e6, "to": 2.5e6, "steps": 2}],
}


@pytest.fixture
def sweep_file(tmp_path):
    def write(spec, name="sweep.json"):
        path = tmp_path / name
        path.write_text(json.dumps(spec))
        return path

    return write
