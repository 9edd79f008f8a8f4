"""Engine folders: resolve a name or path under engines/, load its data, build its model.

An engine folder holds ``engine.toml``. Its ``kind`` selects the model; ``kind = "scaled"`` declares
a flow-scaled copy of another engine folder (see engines/README.md). The loader sits above the
models: it may import cycle/ and tf/, they never import it.
"""

from __future__ import annotations

from pathlib import Path

from .config import ConfigError, Section, open_section
from .paths import engines_dir

MODEL_KINDS = ("gexx-turbojet", "turbofan", "scaled")
MODELS = ("aerothermo", "tf")


def resolve_engine_dir(name_or_path: str | Path) -> Path:
    """An engine folder: a name under engines/ or a path to a folder holding engine.toml. A
    plain name (no folder separator) is looked up under engines/ first, so that a folder of the
    same name where the command runs does not take its place."""
    p = Path(name_or_path)
    root = engines_dir()
    plain = len(p.parts) == 1 and not p.is_absolute()
    for cand in ((root / p, p) if plain else (p,)):
        if (cand / "engine.toml").is_file():
            return cand.resolve()
    names = sorted(d.name for d in root.iterdir() if (d / "engine.toml").is_file()) \
        if root.is_dir() else []
    raise ConfigError(f"engine '{name_or_path}': no engine.toml there or under {root} "
                      f"(available: {', '.join(names) or 'none'})")


def load_engine(name_or_path: str | Path, _seen: tuple[Path, ...] = (), model: str = "aerothermo"):
    """The engine model of a folder (an object with initial_state and step): its aerothermo
    model, or with model="tf" the transfer-function model generated from it (tf.toml)."""
    if model == "tf":
        return _load_tf(name_or_path)
    folder = resolve_engine_dir(name_or_path)
    if folder in _seen:
        raise ConfigError(f"{folder / 'engine.toml'}: scaled engines refer to each other in a loop")
    top = open_section(folder / "engine.toml")
    kind = top.take_str("kind", MODEL_KINDS)
    if kind == "scaled":
        return _load_scaled(folder, top, _seen + (folder,))
    if kind == "turbofan":
        from .cycle.turbofan_data import load_turbofan
        return _full_range(load_turbofan(folder, top), folder)
    from .cycle.gexx_data import load_gexx
    return _full_range(load_gexx(folder, top), folder)


def _load_tf(name_or_path):
    from .tf.model import load_tf
    folder = resolve_engine_dir(name_or_path)
    base = load_engine(folder)
    at = base.running_model
    if at.kind != "turbofan":
        raise ConfigError(f"engine '{name_or_path}': transfer-function models exist for turbofan "
                          f"engines only ({at.p.name} is a {at.kind})")
    tf = load_tf(folder, at)
    if base.capabilities.low_speed:
        from .tf.fullrange import full_range
        from .tf.schema import data_hash
        from .tf.subidle_tables import load_tables
        return full_range(tf, base, load_tables(folder / "tf_subidle.toml", data_hash(folder)))
    return tf


def _full_range(full, folder: Path):
    """The engine through every regime when its folder has low-speed data (lowspeed.toml),
    else the running engine alone (idle and above)."""
    if not (folder / "lowspeed.toml").is_file():
        return full
    from .cycle.fullrange import wrap
    try:
        return wrap(full, folder)
    except (RuntimeError, ValueError, ZeroDivisionError) as exc:
        if isinstance(exc, ConfigError):
            raise
        raise ConfigError(f"{folder / 'lowspeed.toml'}: the low-speed model cannot be anchored "
                          f"on this engine's ground idle: {exc}") from None


def _load_scaled(folder: Path, top: Section, seen: tuple[Path, ...]):
    from .scaling import scale_engine
    name = top.take_str("name")
    base_ref = top.take_str("base")
    base_dir = (folder / base_ref) if (folder / base_ref / "engine.toml").is_file() else base_ref
    base = load_engine(base_dir, seen)
    has_k, has_f = top.has("flow_factor"), top.has("rated_thrust_lbf")
    if has_k == has_f:
        raise top.fail("flow_factor", "give exactly one of flow_factor or rated_thrust_lbf")
    k = top.take_float("flow_factor", 1e-3, 1e3) if has_k else None
    f = top.take_float("rated_thrust_lbf", 1.0, 1e6) if has_f else None
    mass_exp = top.take_float("mass_exponent", 0.0, 3.0) if top.has("mass_exponent") else 1.5
    top.finish()
    if base.capabilities.low_speed:     # scale the running engine, re-anchor its low speeds
        from .cycle.fullrange import FullRangeEngine
        full = scale_engine(base.running_model, name=name, flow_factor=k, rated_thrust_lbf=f,
                            mass_exponent=mass_exp, base_name=str(base_ref))
        return FullRangeEngine(full, base.data, base.ad)
    return scale_engine(base, name=name, flow_factor=k, rated_thrust_lbf=f,
                        mass_exponent=mass_exp, base_name=str(base_ref))


def systems_folder(name_or_path: str | Path) -> Path:
    """The folder whose systems data (oil.toml, start_air.toml, ...) an engine uses: its own, or
    for a flow-scaled engine without its own, its base's (the systems are not scaled: said in
    engines/README.md)."""
    folder = resolve_engine_dir(name_or_path)
    if (folder / "start_air.toml").is_file():
        return folder
    top = open_section(folder / "engine.toml")
    if top.data.get("kind") != "scaled":
        return folder                          # the loaders name the missing file
    ref = str(top.data.get("base", ""))
    base = folder / ref if (folder / ref / "engine.toml").is_file() else ref
    return systems_folder(base)
