"""Where the product's data are: engine folders (engines/) and aircraft (aircraft/, JSBSim's root).

Looked up on each call, in this order (nothing is read at import):
1. the folder named by the environment variable PLUGIN_DATA_DIR (it must hold engines/ and aircraft/);
2. a source checkout: the repository's top-level folders beside the package (editable install);
3. the copy shipped inside the installed package, plugin/_data/ (see setup.py).
"""

from __future__ import annotations

import os
from pathlib import Path

from .config import ConfigError

ENV_VAR = "PLUGIN_DATA_DIR"
_DATA_FOLDERS = ("engines", "aircraft")


class DataNotFound(ConfigError):
    """No folder holding engines/ and aircraft/ (the message says where it looked)."""


def _missing(root: Path) -> list[str]:
    return [f"{name}/" for name in _DATA_FOLDERS if not (root / name).is_dir()]


def _package_dir() -> Path:
    return Path(__file__).resolve().parent


def source_root() -> Path | None:
    """The repository root when running from a source checkout, else None."""
    root = _package_dir().parent
    if (root / "pyproject.toml").is_file() and not _missing(root):
        return root
    return None


def data_root() -> Path:
    """The folder holding engines/ and aircraft/ (also JSBSim's root directory, so that a
    runscript's <use aircraft="B747P"/> resolves to aircraft/B747P/)."""
    env = os.environ.get(ENV_VAR)
    if env:
        root = Path(env).expanduser()
        missing = _missing(root)
        if missing:
            raise DataNotFound(f"{ENV_VAR}={env}: no {' and no '.join(missing)} folder there "
                               f"(it must name a folder holding engines/ and aircraft/)")
        return root.resolve()
    src = source_root()
    if src is not None:
        return src
    installed = _package_dir() / "_data"
    if not _missing(installed):
        return installed
    raise DataNotFound(f"engine and aircraft data not found: {ENV_VAR} is not set, no source "
                       f"checkout at {_package_dir().parent}, no package data at {installed}")


def engines_dir() -> Path:
    return data_root() / "engines"


def aircraft_dir() -> Path:
    return data_root() / "aircraft"


def scripts_dir() -> Path:
    """The runscripts (scenarios) that come with the product: scripts/ beside the data (the
    checkout's scripts/, or the installed package's copy of its *.xml)."""
    return data_root() / "scripts"


def logs_dir() -> Path:
    """Default folder for recordings and reports: logs/ in the current directory (so the README's
    main job, run from the repository root, fills the checkout's logs/; never inside an installed
    package)."""
    return Path.cwd() / "logs"
