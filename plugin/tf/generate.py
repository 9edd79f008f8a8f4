"""`python -m plugin tf-generate ENGINE`: transfer-function data from the engine's aerothermo model.

AIR4548B 4.5: steady-state baselines of corrected outputs against corrected fuel flow at each flight
condition of a grid (altitude x Mach), and the transient coefficients obtained from the aerothermo
model's own partial derivatives (4.5.1.1: "obtained from the partial derivative matrices of a state
space model"): for each baseline point the balanced cycle is perturbed and gives

- each spool's own time constant, its speed perturbed by 1 % with the fuel and the other spool held:
  tau = -dN / dNdot (the lags of Eq. 10: N2 lags its baseline at the fuel flow, N1 its baseline at
  the lagged N2);
- with both speeds held and the fuel at FUEL_RATIOS times the steady fuel, both spools' rates and
  the immediate changes of gross thrust, EGT and P3: the large-signal direct (lead) part of each
  response and the acceleration a slam gives (4.5.3.5: nonlinear methods);
- with N2 and the fuel held and the fan at N1_OFFSETS off its steady speed, the same: the fan
  lagging in an acceleration, leading in a deceleration (Eq. 10's coupled lags, large-signal);
- per degree of burner metal temperature (Eq. 10's TM lag), and the customer-bleed and offtake
  offsets (4.5.1.3).

The data go to ENGINE/tf.toml, and the sub-idle tables (plugin/tf/subidle_tables.py) to
ENGINE/tf_subidle.toml, with their provenance (generator version, a hash of the engine's data
files, the date). Deterministic: the same engine data give the same numbers.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..atmosphere import flight_condition
from ..config import ConfigError
from ..interfaces import engine_inputs, with_loads
from ..units import G_LBM_FT_PER_LBF_S2, P_SL_PSIA, T_SL_DEGR
from .schema import (  # noqa: F401  (data_hash, GENERATED: the generator's API too)
    BLEED_REF_FRAC, FIELDS, FUEL_RATIOS, GENERATED, N1_OFFSETS, OFFTAKE_REF_HP, data_hash)

GENERATOR_VERSION = "2"
ALT_FT = (0.0, 7500.0, 15000.0, 22500.0, 30000.0, 37500.0, 45000.0)
MACH = (0.0, 0.15, 0.3, 0.45, 0.6, 0.75, 0.9)
LEVERS = (0.0, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0)
SPEED_STEP = 0.01
METAL_STEP_DEGR = 50.0
# steady points near idle: the idle governors at these fractions of their settings. Below idle:
# grid nodes' idle corrected speeds differ by ~3 %, and the sub-idle model takes over only at 0.9
# of idle N2. Just above: at high Mach the ram holds N1 above what the first levers demand, so the
# levers alone leave a gap of 10 % N2 there.
IDLE_FRACS = (0.88, 0.92, 0.96, 1.04, 1.08, 1.12, 1.16)


def baselines(at, progress=None, alts=ALT_FT, machs=MACH) -> list[dict]:
    """One dict of corrected curves per grid node (altitude, Mach), ordered alt-major."""
    nodes = []
    total = len(alts) * len(machs)
    for a in alts:
        for m in machs:
            nodes.append(_node(at, a, m))
            if progress:
                progress(len(nodes), total)
    return nodes


def _node(at, alt_ft: float, mach: float) -> dict:
    fc = flight_condition(alt_ft, mach, 0.0, at.p.inlet_recovery)
    th = fc.t2_degR / T_SL_DEGR
    de = fc.p2_psia / P_SL_PSIA
    pts = []
    # near idle: the same engine's steady states with its idle governors set otherwise (the
    # operating line continues below idle, and between the idle and the first levers' points)
    engines = [(_idle_moved(at, f), 0.0) for f in IDLE_FRACS] + [(at, lev) for lev in LEVERS]
    for eng, lev in engines:
        try:
            pts.append(_point(at, eng, lev, fc, th, de))
        except (RuntimeError, ValueError):
            if eng is at:
                raise
            # below idle the cycle may not balance at this condition: the curve starts higher
            continue
    # levers below the idle governor's reach give the same point: keep a strictly rising fuel
    pts.sort(key=lambda p: p["wfc"])
    curve = [pts[0]]
    for p in pts[1:]:
        if p["wfc"] > curve[-1]["wfc"] * 1.002:
            curve.append(p)
    if len(curve) < 3:
        raise ConfigError(f"{at.p.name}: fewer than 3 distinct steady points at {alt_ft:g} ft "
                          f"M{mach:g}")
    # the gross thrust with the fan off its steady speed, less the steady gross thrust at that fan
    # speed (the curve's, continued linearly past its ends): what the core adds or lacks
    n1s = np.array([p["n1c"] for p in curve])
    fgs = np.array([p["fg_core"] + p["fg_bypass"] for p in curve])
    for p in curve:
        for i, d in enumerate(N1_OFFSETS):
            p[f"dfg_d{i}"] = p.pop(f"fgh_d{i}") - _interp_linear(p["n1c"] * (1.0 + d), n1s, fgs)
    out = {k: [] for k in FIELDS}
    for p in curve:
        for key in ("tau_n1", "tau_n2"):
            if not 0.0 < p[key] < 60.0:
                raise ConfigError(f"{at.p.name}: {key} = {p[key]:.3g} s at {alt_ft:g} ft "
                                  f"M{mach:g}: the spool is not stable there")
            out[key].append(p[key])
        for k in ("wfc", "n1c", "n2c", "fg_core", "fg_bypass", "w2c", "core_frac", "egt", "p3",
                  "tm"):
            out[k].append(p[k])
        for k in FIELDS[12:]:
            out[k].append(p[k])
    out["alt_ft"], out["mach"] = alt_ft, mach
    return out


def _point(at, eng, lev: float, fc, th: float, de: float) -> dict:
    """One steady point of a curve (engine eng at lever lev) and its responses, computed
    with the aerothermo engine at."""
    inp = engine_inputs(lev, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach)
    s, o = eng.initial_state(inp)
    # each spool's own time constant: its speed perturbed, fuel and the other speed held
    d1 = held(at, s._replace(n1_rpm=s.n1_rpm * (1.0 + SPEED_STEP)), inp)
    d2 = held(at, s._replace(n2_rpm=s.n2_rpm * (1.0 + SPEED_STEP)), inp)
    tau_n1 = -SPEED_STEP * s.n1_rpm / d1.n1dot_rpm_s
    tau_n2 = -SPEED_STEP * s.n2_rpm / d2.n2dot_rpm_s
    table = fuel_table(at, s, o, inp, th, de)
    table.update(fan_offset_table(at, s, o, inp, th, de))
    # the burner metal colder than steady (as after a slam) takes heat from the gas: N2's
    # rate and EGT per degree of metal temperature, speeds and fuel held (the TM lag of Eq. 10)
    dm = held(at, s._replace(tm_burner_degR=s.tm_burner_degR - METAL_STEP_DEGR), inp)
    table["n2dot_tm"] = -100.0 * dm.n2dot_rpm_s / at.p.n2_design_rpm / math.sqrt(th) \
        / (METAL_STEP_DEGR / th)
    table["n1dot_tm"] = -100.0 * dm.n1dot_rpm_s / at.p.n1_design_rpm / math.sqrt(th) \
        / (METAL_STEP_DEGR / th)
    table["egt_tm"] = -(dm.t45_degR - o.t45_degR) / th / (METAL_STEP_DEGR / th)
    ram_v = fc.v0_ft_s / G_LBM_FT_PER_LBF_S2
    fg_m = dm.thrust_lbf + dm.w2_lbm_s * ram_v - (o.thrust_lbf + o.w2_lbm_s * ram_v)
    table["dfg_tm"] = -fg_m / de / (METAL_STEP_DEGR / th)
    table["dp3_tm"] = -(dm.p3_psia - o.p3_psia) / de / (METAL_STEP_DEGR / th)
    for sub, sub_inp in (("bleed", with_loads(inp, bleed_frac=BLEED_REF_FRAC)),
                         ("offtake", with_loads(inp, offtake_hp=OFFTAKE_REF_HP))):
        table.update(subsystem_offsets(at, s, o, sub_inp, th, de, tau_n1, table, sub))
    core = 1.0 / (1.0 + o.bpr)
    return dict(
        wf=o.wf_pph, wfc=o.wf_pph / (de * math.sqrt(th)),
        n1c=o.n1_pct / math.sqrt(th), n2c=o.n2_pct / math.sqrt(th),
        fg_core=(o.thrust_core_lbf + o.w2_lbm_s * core * ram_v) / de,
        fg_bypass=(o.thrust_bypass_lbf + o.w2_lbm_s * (1.0 - core) * ram_v) / de,
        w2c=o.w2_lbm_s * math.sqrt(th) / de, core_frac=core,
        egt=o.t45_degR / th, p3=o.p3_psia / de, tm=s.tm_burner_degR / th,
        tau_n1=tau_n1, tau_n2=tau_n2, **table,
    )


def _idle_moved(at, frac: float):
    """The aerothermo engine with its idle governors (minimum N2, N1 demand at idle) at frac of
    their settings and its minimum-fuel limits (flow, deceleration schedule) halved so that they
    do not hold it above the governed point: to reach the steady operating line near idle."""
    c = at.p.control
    return type(at)(replace(at.p, control=replace(
        c, n2_min_pct=c.n2_min_pct * frac, n1c_idle_pct=c.n1c_idle_pct * frac,
        flight_idle_n2_pct=tuple(v * frac for v in c.flight_idle_n2_pct),
        approach_idle_n2_pct=tuple(v * frac for v in c.approach_idle_n2_pct),
        wf_min_pph=0.5 * c.wf_min_pph, ru_decel=tuple(0.5 * v for v in c.ru_decel))))


def _interp_linear(x, xs, ys):
    """np.interp with the end segments continued."""
    if x < xs[0]:
        return ys[0] + (x - xs[0]) * (ys[1] - ys[0]) / (xs[1] - xs[0])
    if x > xs[-1]:
        return ys[-1] + (x - xs[-1]) * (ys[-1] - ys[-2]) / (xs[-1] - xs[-2])
    return float(np.interp(x, xs, ys))


def fan_offset_table(at, s, o, inp, th: float, de: float) -> dict:
    """With N2 and the fuel held and the fan at N1_OFFSETS off its steady speed: both spools'
    corrected rates (%/s), the changes of EGT and P3 and the gross thrust (corrected; made relative
    to the steady curve by the caller)."""
    ram_v = inp.flight.v0_ft_s / G_LBM_FT_PER_LBF_S2
    fg0 = (o.thrust_lbf + o.w2_lbm_s * ram_v) / de
    rows = _held_responses(at, o, inp, th, de,
                           [s._replace(n1_rpm=s.n1_rpm * (1.0 + d)) for d in N1_OFFSETS],
                           N1_OFFSETS, (0.0, (0.0, 0.0, fg0, 0.0, 0.0)),
                           lambda r: (r.thrust_lbf + r.w2_lbm_s * ram_v) / de)
    return _named(rows, ("n2dot", "n1dot", "fgh", "degt", "dp3"), "d")


def _held_responses(at, o, inp, th: float, de: float, states, knots, steady, thrust):
    """For each held state (one per knot): N2's and N1's corrected rates (%/s), thrust(r), and the
    changes of EGT and P3 (corrected) from the steady outputs o. Where the cycle cannot be
    balanced that far off its steady state (off its maps), each value continues the line through
    the two nearest good knots, the steady point (knot, values) among them."""
    rth = math.sqrt(th)
    rows = []
    for st in states:
        try:
            with np.errstate(all="ignore"):
                r = held(at, st, inp)
            v = (100.0 * r.n2dot_rpm_s / at.p.n2_design_rpm / rth,
                 100.0 * r.n1dot_rpm_s / at.p.n1_design_rpm / rth,
                 thrust(r), (r.t45_degR - o.t45_degR) / th, (r.p3_psia - o.p3_psia) / de)
            v = tuple(float(x) for x in v)
            if not all(math.isfinite(x) for x in v):
                raise ValueError
        except (RuntimeError, ValueError, TypeError, ZeroDivisionError, OverflowError):
            v = None
        rows.append(v)
    pts = sorted([steady] + [(x, v) for x, v in zip(knots, rows) if v])
    for k, (x, v) in enumerate(zip(knots, rows)):
        if v is None:
            (xa, va), (xb, vb) = sorted(pts, key=lambda p: abs(p[0] - x))[:2]
            rows[k] = tuple(a + (x - xa) * (b - a) / (xb - xa) for a, b in zip(va, vb))
    return rows


def _named(rows, names, tag: str) -> dict:
    """{name_tagi: value} from rows of values in names' order, one row per knot i."""
    return {f"{name}_{tag}{i}": row[j] for j, name in enumerate(names)
            for i, row in enumerate(rows)}


def held(at, s, inp):
    """The balanced cycle at the state's speeds, fuel and metal temperature, the turbine loss
    guesses at their fixed point (TurbofanEngine.rebalance): outputs and both spool rates."""
    return at.rebalance(s, inp)[1]


def subsystem_offsets(at, s, o, inp_sub, th, de, tau_n1, table, sub) -> dict:
    """Offsets of the N2-scheduled baselines for a subsystem (bleed or offtake) at its reference
    amount: the cycle rebalanced with it, speeds and fuel held, gives the change of N2's and N1's
    rates and of EGT, P3 and gross thrust; the steady fuel at this N2 moves by what nulls N2's rate
    change (with the fuel's own rate slope, from the 1.4 x table), and the outputs by their direct
    change plus that fuel's (from the same table); N1's steady speed at this N2 by its rate change
    times its time constant."""
    r = held(at, s, inp_sub)
    rth = math.sqrt(th)
    d_n2 = 100.0 * r.n2dot_rpm_s / at.p.n2_design_rpm / rth
    d_n1 = 100.0 * r.n1dot_rpm_s / at.p.n1_design_rpm / rth
    wfc = s.wf_pph / (de * rth)
    i14 = FUEL_RATIOS.index(1.4)                               # the 1.4 x fuel point
    per_wfc = lambda key: table[f"{key}_q{i14}"] / (0.4 * wfc)  # noqa: E731  (per corrected pph)
    dwfc = -d_n2 / per_wfc("n2dot")
    return {f"{sub}_wfc": dwfc,
            f"{sub}_n1c": tau_n1 * (d_n1 + per_wfc("n1dot") * dwfc),
            f"{sub}_egt": (r.t45_degR - o.t45_degR) / th + per_wfc("degt") * dwfc,
            f"{sub}_p3": (r.p3_psia - o.p3_psia) / de + per_wfc("dp3") * dwfc,
            f"{sub}_fg": (r.thrust_lbf - o.thrust_lbf) / de + per_wfc("dfg") * dwfc}


def fuel_table(at, s, o, inp, th: float, de: float) -> dict:
    """With both speeds held and the fuel at FUEL_RATIOS times the steady fuel: N2's and N1's
    corrected rates (%/s) and the changes of net thrust, EGT and P3 (corrected) from the steady
    values (_held_responses)."""
    rows = _held_responses(at, o, inp, th, de, [s._replace(wf_pph=s.wf_pph * q)
                                                for q in FUEL_RATIOS],
                           FUEL_RATIOS, (1.0, (0.0,) * 5),
                           lambda r: (r.thrust_lbf - o.thrust_lbf) / de)
    return _named(rows, ("n2dot", "n1dot", "dfg", "degt", "dp3"), "q")


def write_toml(path: Path, nodes: list[dict], provenance: dict, alts=ALT_FT,
               machs=MACH) -> None:
    lines = ["# Transfer-function model data, generated by `python -m plugin tf-generate` from the",
             "# engine's aerothermo model (plugin/tf/generate.py). Do not edit: regenerate.",
             "# Corrected values: wfc = Wf / (delta2 sqrt(theta2)) pph; n1c, n2c = N / sqrt(theta2) %;",
             "# fg_* = gross thrust / delta2 lbf; w2c = W2 sqrt(theta2) / delta2 lbm/s, core_frac its",
             "# core share; egt = T45 / theta2, tm = burner metal / theta2 degR;",
             "# p3 / delta2 psia; tau_* s; with the speeds held and the fuel at "
             + ", ".join(f"{q:g}" for q in FUEL_RATIOS) + " x the steady",
             "# fuel (_q0.._q4): n2dot, n1dot = N2c, N1c rates %/s, dfg, degt, dp3 = changes of",
             "# gross thrust, EGT, P3; with the fan at "
             + ", ".join(f"{d:+g}" for d in N1_OFFSETS) + " of its steady speed, N2 and",
             "# fuel held (_d0.._d5): the same rates and changes (dfg: gross thrust less the",
             "# steady gross thrust at that fan speed); n2dot_tm, n1dot_tm, egt_tm, dfg_tm,",
             "# dp3_tm: per degR of burner metal; bleed_*, offtake_*: offsets at this N2 per",
             f"# {BLEED_REF_FRAC:g} customer bleed and {OFFTAKE_REF_HP:g} hp offtake.", "",
             "[provenance]"]
    for k, v in provenance.items():
        lines.append(f'{k} = "{v}"')
    lines += ["", "[grid]", f"alt_ft = {list(alts)}", f"mach = {list(machs)}", ""]
    for nd in nodes:
        lines.append("[[node]]")
        lines.append(f"alt_ft = {nd['alt_ft']!r}")
        lines.append(f"mach = {nd['mach']!r}")
        for k in FIELDS:
            lines.append(f"{k} = [{', '.join(f'{v:.10g}' for v in nd[k])}]")
        lines.append("")
    path.write_text("\n".join(lines))
