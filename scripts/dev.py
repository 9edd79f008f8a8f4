"""Bootstrap for a fresh machine with only Python 3.11+: make .venv, install, then run.

    python3 scripts/dev.py run    # set up, then the main job (see README)
    python3 scripts/dev.py test   # set up, then the whole test suite

Only the standard library is used here, so it runs before anything is installed.
"""

from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import threading
import time
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VENV = ROOT / ".venv"
PY = VENV / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
STAMP = VENV / ".installed"
TOOLS_STAMP = VENV / ".test-tools"
# a real third-party MAVLink station for the instructor tests (tests/test_instructor_mavproxy.py):
# MAVProxy without its optional GUI and map dependencies (matplotlib, opencv, vtk: several hundred
# MB it does not need to send commands), with the one it does need
TEST_TOOLS = ["MAVProxy==1.8.75", "pyserial==3.5"]

MAIN_JOB = ["-m", "plugin", "fly", str(ROOT / "scripts" / "b747p_cold_start_takeoff.xml"),
            "--csv", "logs/b747p_cold_start_takeoff.csv", "--every", "12"]


def ensure_env() -> None:
    if sys.version_info < (3, 11):
        sys.exit(f"Python 3.11 or newer is needed, this is {sys.version.split()[0]}")
    want = hashlib.sha256((ROOT / "pyproject.toml").read_bytes()).hexdigest()
    if STAMP.is_file() and STAMP.read_text() == want and PY.is_file():
        return
    if not PY.is_file():
        print(f"creating {VENV}", flush=True)
        venv.EnvBuilder(with_pip=True).create(VENV)
    print("installing the package and its dependencies jsbsim, numpy, pymavlink, rerun-sdk, "
          "numba, pytest (first run only, about 40 s)", flush=True)
    pip_install(["-e", f"{ROOT}[test]"])
    STAMP.write_text(want)


def ensure_test_tools() -> None:
    want = " ".join(TEST_TOOLS)
    if TOOLS_STAMP.is_file() and TOOLS_STAMP.read_text() == want:
        return
    print("installing the test tools " + want + " (first run only)", flush=True)
    pip_install(["--no-deps", *TEST_TOOLS])
    TOOLS_STAMP.write_text(want)


def pip_install(args: list[str]) -> None:
    """pip install, showing one line per package and, when pip is silent, a line every 5 s."""
    proc = subprocess.Popen([str(PY), "-m", "pip", "install", "--disable-pip-version-check",
                             "--progress-bar", "off", *args],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    t0 = time.monotonic()
    last = [t0]                      # when pip or the heartbeat last printed
    done = threading.Event()

    def heartbeat() -> None:
        while not done.wait(1.0):
            if time.monotonic() - last[0] >= 5.0:
                print(f"  ... still installing ({time.monotonic() - t0:.0f} s)", flush=True)
                last[0] = time.monotonic()

    threading.Thread(target=heartbeat, daemon=True).start()
    tail: list[str] = []
    for line in proc.stdout:
        tail = (tail + [line])[-40:]
        if line.startswith(("Collecting", "Building", "Installing", "Successfully", "ERROR")):
            print("  " + line.rstrip(), flush=True)
            last[0] = time.monotonic()
    rc = proc.wait()
    done.set()
    if rc != 0:
        sys.stdout.write("".join(tail))
        sys.exit(f"pip install failed (exit status {rc})")


def main(argv: list[str]) -> int:
    what = argv[0] if argv else "run"
    if what not in ("run", "test"):
        print(__doc__)
        return 2
    ensure_env()
    if what == "run":        # outputs go to logs/ of the current folder (the repository root)
        Path("logs").mkdir(exist_ok=True)
        print("flying the main job next: python -m plugin fly "
              "scripts/b747p_cold_start_takeoff.xml (about 40 s; a progress line every 5 s)",
              flush=True)
        cmd = [str(PY), *MAIN_JOB]
    else:
        ensure_test_tools()
        os.chdir(ROOT)
        # one worker per core; tests sharing a flight stay on one worker (xdist_group)
        cmd = [str(PY), "-m", "pytest", "-q", "-n", "auto", "--dist", "loadgroup", *argv[1:]]
    return subprocess.run(cmd).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
