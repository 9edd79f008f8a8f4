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
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VENV = ROOT / ".venv"
PY = VENV / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
STAMP = VENV / ".installed"

MAIN_JOB = ["-m", "plugin", "fly", "scripts/b747p_cold_start_takeoff.xml", "--csv",
            "logs/b747p_cold_start_takeoff.csv", "--every", "12"]


def ensure_env() -> None:
    if sys.version_info < (3, 11):
        sys.exit(f"Python 3.11 or newer is needed, this is {sys.version.split()[0]}")
    want = hashlib.sha256((ROOT / "pyproject.toml").read_bytes()).hexdigest()
    if STAMP.is_file() and STAMP.read_text() == want and PY.is_file():
        return
    if not PY.is_file():
        print(f"creating {VENV}", flush=True)
        venv.EnvBuilder(with_pip=True).create(VENV)
    print("installing the package and its dependencies (first run only)", flush=True)
    subprocess.run([str(PY), "-m", "pip", "install", "--disable-pip-version-check", "-q",
                    "-e", f"{ROOT}[test]"], check=True)
    STAMP.write_text(want)


def main(argv: list[str]) -> int:
    what = argv[0] if argv else "run"
    if what not in ("run", "test"):
        print(__doc__)
        return 2
    ensure_env()
    os.chdir(ROOT)
    (ROOT / "logs").mkdir(exist_ok=True)
    if what == "run":
        cmd = [str(PY), *MAIN_JOB]
    else:
        cmd = [str(PY), "-m", "pytest", "-q", *argv[1:]]
    return subprocess.run(cmd).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
