"""Shared helpers: the real command line, in this process (`cli`) or in a subprocess (`run_cli`,
where a test needs a process of its own: signals, the README's commands, an installed package);
flights shared by several tests, flown once per test session; engines loaded once."""

from __future__ import annotations

import csv
import io
import os
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))


@dataclass
class Result:
    returncode: int
    stdout: str
    stderr: str


def run_cli(*args: str, cwd: Path = ROOT, check: bool = True) -> subprocess.CompletedProcess:
    """python -m plugin ARGS in a subprocess."""
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.run([sys.executable, "-m", "plugin", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)
    if check and proc.returncode != 0:
        raise AssertionError(f"exit {proc.returncode}\nstdout:\n{proc.stdout}\nstderr:\n{proc.stderr}")
    return proc


def cli(*args: str, check: bool = True) -> Result:
    """python -m plugin ARGS in this process: the same parser and commands, stdout and stderr
    captured (JSBSim's own console output is not Python's and is not captured)."""
    from plugin.__main__ import main
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        try:
            rc = main([str(a) for a in args])
        except SystemExit as exc:              # argparse's usage errors
            rc = exc.code if isinstance(exc.code, int) else 2
    res = Result(rc, out.getvalue(), err.getvalue())
    if check and rc != 0:
        raise AssertionError(f"exit {rc}\nstdout:\n{res.stdout}\nstderr:\n{res.stderr}")
    return res


def csv_rows(text: str) -> list[dict]:
    return list(csv.DictReader(io.StringIO(text)))


@dataclass
class Flown:
    """A flight flown once for the session: its CSV rows, report and recording."""
    rows: list
    stdout: str
    stderr: str
    rrd: Path | None


class Flights:
    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.cache: dict = {}

    def __call__(self, script: str, *args: str, every: int = 1, record: bool = False) -> Flown:
        key = (script, args, every, record)
        if key not in self.cache:
            k = len(self.cache)
            out = self.folder / f"flight{k}.csv"
            rrd = self.folder / f"flight{k}.rrd" if record else None
            rec = ["--rerun", str(rrd)] if record else ["--no-rerun"]
            res = cli("fly", str(ROOT / "scripts" / script), *args, *rec, "--csv", str(out),
                      "--every", str(every))
            self.cache[key] = Flown(csv_rows(out.read_text()), res.stdout, res.stderr, rrd)
        return self.cache[key]


@pytest.fixture(scope="session")
def flights(tmp_path_factory) -> Flights:
    """flights(script, *options): the runscript under scripts/ flown once per session."""
    return Flights(tmp_path_factory.mktemp("flights"))


@pytest.fixture(scope="session")
def gexx():
    from plugin.engines import load_engine
    return load_engine("gexx")


def pytest_configure(config):
    """Before any test (under pytest-xdist: in the controller, before the workers start), one
    process compiles the kernels into numba's disk cache, or finds them there: no test's process
    then spends its time, or its timeout, compiling (a fresh clone's first run, as in CI)."""
    if hasattr(config, "workerinput") or os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("",
                                                                                          "0"):
        return
    # any command does it (plugin/__main__.py): the shortest
    proc = subprocess.run([sys.executable, "-m", "plugin", "engine", "gexx", "--until", "0"],
                          cwd=ROOT, capture_output=True, text=True, timeout=1800,
                          env=dict(os.environ, PYTHONPATH=str(ROOT)))
    if proc.returncode != 0:
        raise pytest.UsageError(f"compiling the kernels failed:\n{proc.stderr[-3000:]}")


def pytest_collection_modifyitems(config, items):
    """The long tests first: spread over the workers (pytest-xdist) from the start, they finish
    together instead of one of them running alone at the end."""
    items.sort(key=lambda it: 0 if it.get_closest_marker("slow") else 1)
