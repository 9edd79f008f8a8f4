"""Packaging: where the data are found (plugin/paths.py), and (slow) a non-editable install from a
wheel into a fresh virtual environment runs `engine` and `fly` from an unrelated directory."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

from plugin import paths

ROOT = Path(__file__).resolve().parent.parent
DEPS = ("jsbsim", "numpy", "pymavlink", "rerun", "numba")
# what `pip install .` would not need: kept out of the copy the wheel is built from
NOT_SOURCE = (".git", ".venv", "build", "dist", "logs", "*.egg-info", "__pycache__", "*.pyc",
              ".pytest_cache")


# --- where the data are (fast) ------------------------------------------------------------------

def test_source_checkout_is_found(monkeypatch):
    monkeypatch.delenv(paths.ENV_VAR, raising=False)
    assert paths.data_root() == ROOT
    assert (paths.engines_dir() / "cf6-class" / "engine.toml").is_file()
    assert (paths.aircraft_dir() / "B747P" / "B747P.xml").is_file()   # <use aircraft="B747P"/>


def test_env_var_names_the_data(monkeypatch, tmp_path):
    (tmp_path / "engines").mkdir()
    (tmp_path / "aircraft").mkdir()
    monkeypatch.setenv(paths.ENV_VAR, str(tmp_path))
    assert paths.data_root() == tmp_path.resolve()
    assert paths.engines_dir() == tmp_path.resolve() / "engines"


def test_env_var_without_data_is_one_clear_line(monkeypatch, tmp_path):
    (tmp_path / "engines").mkdir()
    monkeypatch.setenv(paths.ENV_VAR, str(tmp_path))
    with pytest.raises(paths.DataNotFound) as exc:
        paths.data_root()
    msg = str(exc.value)
    assert paths.ENV_VAR in msg and "aircraft/" in msg and "\n" not in msg


def test_nothing_found_says_where_it_looked(monkeypatch, tmp_path):
    from plugin.config import ConfigError
    monkeypatch.delenv(paths.ENV_VAR, raising=False)
    fake_pkg = tmp_path / "site-packages" / "plugin"
    fake_pkg.mkdir(parents=True)
    monkeypatch.setattr(paths, "_package_dir", lambda: fake_pkg)
    with pytest.raises(ConfigError) as exc:
        paths.data_root()
    msg = str(exc.value)
    assert isinstance(exc.value, paths.DataNotFound)
    assert paths.ENV_VAR in msg and str(fake_pkg / "_data") in msg and "\n" not in msg


def test_installed_package_data_is_found(monkeypatch, tmp_path):
    monkeypatch.delenv(paths.ENV_VAR, raising=False)
    fake_pkg = tmp_path / "site-packages" / "plugin"
    for name in ("engines", "aircraft"):
        (fake_pkg / "_data" / name).mkdir(parents=True)
    monkeypatch.setattr(paths, "_package_dir", lambda: fake_pkg)
    assert paths.data_root() == fake_pkg / "_data"
    assert paths.logs_dir() == Path.cwd() / "logs"


# --- a real wheel, a fresh venv (slow) -----------------------------------------------------------

def _can_build_wheels_offline() -> bool:
    try:
        import setuptools
    except ImportError:
        return False
    major, minor = (int(x) for x in setuptools.__version__.split(".")[:2])
    if (major, minor) >= (70, 1):          # bdist_wheel built in
        return True
    try:
        import wheel  # noqa: F401
        return True
    except ImportError:
        return False


def _run(cmd, cwd, env=None, timeout=600):
    proc = subprocess.run([str(c) for c in cmd], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=timeout)
    assert proc.returncode == 0, (f"{' '.join(map(str, cmd))}: exit {proc.returncode}\n"
                                  f"stdout:\n{proc.stdout[-3000:]}\nstderr:\n{proc.stderr[-3000:]}")
    return proc


def _fresh_venv(where: Path) -> tuple[Path, Path | None]:
    """A new venv; the large dependencies come from the base interpreter (--system-site-packages)
    if it has them, else from this interpreter's site-packages through a .pth file written after
    the wheel is installed (so that pip never sees this checkout's editable install)."""
    base = Path(getattr(sys, "_base_executable", sys.executable))
    probe = subprocess.run([str(base), "-c", "import " + ", ".join(DEPS)], capture_output=True)
    system = probe.returncode == 0
    cmd = [sys.executable, "-m", "venv", str(where)] + (["--system-site-packages"] if system else [])
    _run(cmd, cwd=where.parent)
    py = where / ("Scripts/python.exe" if os.name == "nt" else "bin/python")
    return py, None if system else Path(sysconfig.get_paths()["purelib"])


@pytest.mark.slow
def test_wheel_installs_and_flies(tmp_path):
    if not _can_build_wheels_offline():
        pytest.fail("this venv's setuptools cannot build a wheel offline: "
                    "pip install 'setuptools>=70.1' (the [test] extra has it)")
    src = tmp_path / "src"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns(*NOT_SOURCE))
    dist = tmp_path / "dist"
    _run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
          "--disable-pip-version-check", "-q", "-w", dist, src], cwd=tmp_path)
    (wheel,) = dist.glob("*.whl")

    names = set(zipfile.ZipFile(wheel).namelist())
    for pkg in sorted(p.parent for p in (ROOT / "plugin").rglob("__init__.py")):
        rel = pkg.relative_to(ROOT).as_posix()
        assert f"{rel}/__init__.py" in names, f"subpackage {rel} missing from the wheel"
    for folder in ("engines", "aircraft"):
        for f in (ROOT / folder).rglob("*"):
            if f.is_file() and "__pycache__" not in f.parts:
                rel = f.relative_to(ROOT).as_posix()
                assert f"plugin/_data/{rel}" in names, f"{rel} missing from the wheel"
    for f in (ROOT / "scripts").glob("*.xml"):                  # the scenarios users fly
        assert f"plugin/_data/scripts/{f.name}" in names, f"scripts/{f.name} missing"
    assert not any(n.startswith("plugin/_data/scripts/") and not n.endswith(".xml")
                   for n in names)                             # not the report scripts
    assert not any(n.startswith(("engines/", "aircraft/", "tests/")) for n in names)

    py, deps = _fresh_venv(tmp_path / "venv")
    _run([py, "-m", "pip", "install", "--no-deps", "--disable-pip-version-check", "-q", wheel],
         cwd=tmp_path)
    if deps is not None:
        purelib = _run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                       cwd=tmp_path).stdout.strip()
        (Path(purelib) / "_deps_from_dev_venv.pth").write_text(f"{deps}\n")

    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", paths.ENV_VAR, "VIRTUAL_ENV", "PYTHONHOME")}
    where = _run([py, "-c", "import plugin, plugin.paths as p; print(plugin.__file__); "
                  "print(p.data_root())"], cwd=work, env=env).stdout.split("\n")
    venv = (tmp_path / "venv").resolve()
    assert Path(where[0]).resolve().is_relative_to(venv), where[0]
    assert Path(where[1]).resolve() == Path(where[0]).resolve().parent / "_data"

    eng = _run([py, "-m", "plugin", "engine", "cf6-class", "--until", "1"], cwd=work, env=env)
    assert eng.stdout.strip(), eng.stderr

    script = (ROOT / "scripts" / "b747p_takeoff_roll.xml").read_text()
    assert 'end="30.0"' in script
    (work / "roll.xml").write_text(script.replace('end="30.0"', 'end="2.0"'))
    _run([py, "-m", "plugin", "fly", "roll.xml", "--no-rerun", "--csv", "out.csv"], cwd=work,
         env=env)
    rows = (work / "out.csv").read_text().splitlines()
    assert rows[0].startswith("time_s") and len(rows) > 100, rows[:3]
    assert not (Path(where[0]).parent / "logs").exists()
