"""Build hook only (everything else is declared in pyproject.toml): ship the data folders engines/
and aircraft/ inside the wheel as plugin/_data/engines and plugin/_data/aircraft, and the
runscripts users fly (scripts/*.xml) as plugin/_data/scripts, where plugin/paths.py finds them
once installed. The repository keeps them at its top level; an editable
install (scripts/dev.py) reads them in place and copies nothing."""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

DATA_FOLDERS = ("engines", "aircraft")
RUNSCRIPTS = "scripts"          # only its *.xml: the scenarios, not the report scripts


class build_py_with_data(build_py):
    def run(self):
        if getattr(self, "editable_mode", False):
            super().run()
            return
        # an in-tree build (pip install .) reuses build/lib: clear it, or modules deleted or moved
        # since the last build would still ship
        shutil.rmtree(Path(self.build_lib, "plugin"), ignore_errors=True)
        super().run()
        here = Path(__file__).resolve().parent
        for name in DATA_FOLDERS:
            dst = Path(self.build_lib, "plugin", "_data", name)
            if dst.exists():
                shutil.rmtree(dst)
            shutil.copytree(here / name, dst,
                            ignore=shutil.ignore_patterns("__pycache__", "*.pyc", ".*"))
        dst = Path(self.build_lib, "plugin", "_data", RUNSCRIPTS)
        dst.mkdir(parents=True, exist_ok=True)
        for f in sorted((here / RUNSCRIPTS).glob("*.xml")):
            shutil.copy2(f, dst / f.name)


setup(cmdclass={"build_py": build_py_with_data})
