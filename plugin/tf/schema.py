"""The transfer-function data's schema, shared by the runtime (plugin/tf/model.py) and the offline
generator (plugin/tf/generate.py): the fields of ENGINE/tf.toml, the knots of its large-signal
responses, the subsystems' reference amounts and the hash that ties the data to the engine's."""

from __future__ import annotations

import hashlib
from pathlib import Path

GENERATED = ("tf.toml", "tf_subidle.toml")      # the generator's outputs: not engine data
# the data of the systems around the engine (plugin/systems/): not what the TF model is made of
SYSTEMS_DATA = ("oil.toml", "reverser.toml", "start_air.toml", "autostart.toml",
                "indications.toml", "fire.toml", "malfunctions.toml")
# fuel flows, as fractions of the steady one, at which the rates and outputs are tabulated
# (speeds held): the large-signal response of a slam, whose acceleration and deceleration
# schedules reach 3 and 0.3 times the steady fuel at altitude (4.5.3.5: nonlinear methods)
FUEL_RATIOS = (0.3, 0.6, 1.4, 2.0, 3.0)
# the fan's speed off its steady value at the held N2, as a fraction of that value, at which the
# rates and outputs are tabulated (fuel steady): a lagging fan in an acceleration, a leading one in
# a deceleration (the N1 lag of Eq. 10, large-signal: its torque is far from linear there)
N1_OFFSETS = (-0.3, -0.15, -0.05, 0.05, 0.15, 0.3)
FIELDS = ("wfc", "n1c", "n2c", "fg_core", "fg_bypass", "w2c", "core_frac", "egt", "p3", "tm",
          "tau_n1", "tau_n2", "n2dot_tm", "n1dot_tm", "egt_tm", "dfg_tm", "dp3_tm") + tuple(
              f"{y}_q{i}" for y in ("n2dot", "n1dot", "dfg", "degt", "dp3")
              for i in range(len(FUEL_RATIOS))) \
    + tuple(f"{y}_d{i}" for y in ("n2dot", "n1dot", "dfg", "degt", "dp3")
            for i in range(len(N1_OFFSETS))) \
    + tuple(f"{sub}_{y}" for sub in ("bleed", "offtake")
            for y in ("wfc", "n1c", "egt", "p3", "fg"))
# subsystem offsets (AIR4548B 4.5.1.3) per these amounts of customer bleed and HP offtake
BLEED_REF_FRAC = 0.05
OFFTAKE_REF_HP = 200.0


def data_hash(folder: Path) -> str:
    """sha256 over the engine's data files (not the generated TF data, nor its systems' data):
    the folder's own, and those its engine.toml [files] table names elsewhere (cf6-class reads
    maps from ../gexx/), so that a change to either makes the TF data stale."""
    import tomllib
    h = hashlib.sha256()
    for f in sorted(folder.iterdir()):
        if f.is_file() and f.suffix == ".toml" and f.name not in GENERATED + SYSTEMS_DATA:
            h.update(f.name.encode())
            h.update(f.read_bytes())
    try:
        files = tomllib.loads((folder / "engine.toml").read_text()).get("files", {})
    except (OSError, tomllib.TOMLDecodeError):
        files = {}
    for key in sorted(files):
        name = files[key]
        if isinstance(name, str) and (folder / name).resolve().parent != folder.resolve():
            path = folder / name
            h.update(name.encode())
            h.update(path.read_bytes() if path.is_file() else b"")
    return h.hexdigest()
