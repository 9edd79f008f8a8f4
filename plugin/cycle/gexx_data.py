"""Loader of a GEXX-type engine folder (engine.toml and the files it names) into GexxParams."""

from __future__ import annotations

from pathlib import Path

from ..config import ConfigError, Section, load, open_named
from ..control.gexx import GexxControl
from .burner import Burner
from .compressor import CompressorMap
from .gas import GasModel
from .nozzle import Nozzle
from .turbine import TurbineMap
from .turbojet import GexxEngine, GexxParams, InputRanges, Time0Tables
from .volume import Volume


def _ranges(s: Section) -> InputRanges:
    r = load(InputRanges, s)
    for lo, hi in (("pla_min", "pla_max"), ("p2_min_psia", "p2_max_psia"),
                   ("t2_min_degR", "t2_max_degR"), ("pamb_min_psia", "pamb_max_psia"),
                   ("bleed_min_frac", "bleed_max_frac")):
        if getattr(r, lo) >= getattr(r, hi):
            raise s.fail(lo, f"must be below {hi}")
    if not r.pla_min <= r.pla_default <= r.pla_max:
        raise s.fail("pla_default", f"must lie in [pla_min, pla_max] = [{r.pla_min}, {r.pla_max}]")
    return r


def load_gexx(folder: Path, top: Section) -> GexxEngine:
    name = top.take_str("name")
    native_dt = top.take_float("native_dt_s", 1e-4, 1.0)
    max_step = top.take_float("max_step_s", 1e-4, 1.0)
    design_speed = top.take_float("design_speed_rpm", 1.0, 1e6)
    cgain = top.take_float("corrected_speed_gain", 1e-6, 10.0)
    files = top.section("files")
    gas = GasModel.from_section(open_named(folder, files, "gas"))
    comp = CompressorMap.from_section(open_named(folder, files, "compressor"))
    turb = TurbineMap.from_section(open_named(folder, files, "turbine"))
    ctrl = GexxControl.from_section(open_named(folder, files, "control"))
    t0 = load(Time0Tables, open_named(folder, files, "time0"))
    files.finish()
    ranges = _ranges(top.section("inputs"))
    cf = top.section("compressor_flow")
    cool = top.section("cooling")
    tsec = top.section("turbine")
    ex = top.section("exhaust")
    sh = top.section("shaft")
    inst = top.section("installation")
    params = GexxParams(
        name=name, native_dt_s=native_dt, max_step_s=max_step, design_speed_rpm=design_speed,
        corrected_speed_gain=cgain, ranges=ranges,
        map_flow_factor=cf.take_float("map_flow_factor", 0.1, 10),
        corrected_flow_gain=cf.take_float("corrected_flow_gain", 0.1, 10),
        reynolds_p_gain=cf.take_float("reynolds_p_gain", 0, 1e4),
        reynolds_t2_gain=cf.take_float("reynolds_t2_gain", 1e-6, 10),
        cool_chargeable_frac=cool.take_float("hpt_chargeable_frac", 0, 0.5),
        cool_nonchargeable_frac=cool.take_float("hpt_nonchargeable_frac", 0, 0.5),
        turbine_gh_relax=tsec.take_float("gh_relax", 0, 10),
        turbine_loss_relax=tsec.take_float("loss_relax", 0, 2),
        exhaust_loss_coeff=ex.take_float("duct_loss_coeff", 0, 1),
        inertia_slug_ft2=sh.take_float("inertia_slug_ft2", 1e-4, 1e5),
        accel_const=sh.take_float("accel_const", 1.0, 1e7),
        accessory_c2=sh.take_float("accessory_c2", 0, 1),
        accessory_c3=sh.take_float("accessory_c3", 0, 1),
        accessory_scale=sh.take_float("accessory_scale", 0, 10),
        inlet_recovery=inst.take_float("inlet_recovery", 0.5, 1.0),
        gas=gas, compressor=comp, burner=Burner.from_section(top.section("burner")),
        turbine=turb, volume=Volume.from_section(top.section("volume")),
        nozzle=Nozzle.from_section(top.section("nozzle")), control=ctrl, time0=t0,
    )
    tsec.take_float("design_flow_ref", 0, 1e4)   # declared in the listing, not used by it
    for sec in (cf, cool, tsec, ex, sh, inst):
        sec.finish()
    top.finish()
    if params.native_dt_s <= 0:
        raise ConfigError(f"{folder}: native_dt_s must be positive")
    return GexxEngine(params)
