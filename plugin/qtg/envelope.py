"""The windmill and relight envelope as a picture: over altitude x airspeed the cf6-class engine,
running, is cut off, runs down to a steady windmill, then gets fuel and ignition without the
starter (a windmill relight); relit = in run within 30 s of fuel on. And the steady windmill
speeds against the generic referred windmill-speed relation.

References (../shared/reference/plausibility.md, "Windmill, relight, rundown"):
  - windmill relight envelope of the A320neo: above 260 kt below FL200, 280 kt above FL200,
    light-up within 30 s. Only points inside it are judged; the ones outside are shown.
  - windmill referred speed (Walsh & Fletcher chart, digitised in the JSBSimTesting notebook):
    N_ref = 50 M % for M <= 0.4, 20 + 33 (M - 0.4) % above; N = N_ref sqrt(theta2).
"""

from __future__ import annotations

import math

from ..atmosphere import isa
from ..interfaces import outputs, with_command
from ..units import P_SL_PSIA, T_SL_DEGR
from . import Band, Plot, QtgTest, Result, Series
from .runs import inputs_at

ENGINE = "cf6-class"
DT_S = 0.02                   # below idle: the sub-idle runs' step (CLI tests, tf_report)
CRUISE_THROTTLE = 0.8         # the power the engine runs at before the cut
ALTS_FT = (5000.0, 12500.0, 20000.0, 27500.0, 35000.0)
KCAS = (150.0, 200.0, 250.0, 300.0, 350.0)
QUICK_ALTS_FT = (12500.0, 27500.0)
QUICK_KCAS = (200.0, 300.0)
# steady windmill: N2 changes by less than STEADY_DN2_PCT over STEADY_WINDOW_S (0.05 %/s),
# looked for from WINDMILL_MIN_S after the cut until WINDMILL_MAX_S (quick: a fixed short time)
STEADY_DN2_PCT, STEADY_WINDOW_S = 0.25, 5.0
WINDMILL_MIN_S, WINDMILL_MAX_S, QUICK_WINDMILL_S = 20.0, 180.0, 10.0
RELIGHT_S = 30.0              # A320neo: light-up within 30 s (plausibility.md)
# A320neo windmill relight envelope (plausibility.md): above 260 kt below FL200, 280 kt above
ENV_SPLIT_FT, ENV_LOW_KCAS, ENV_HIGH_KCAS = 20000.0, 260.0, 280.0
WM_TOL_FRAC = 0.20            # our band around a generic chart (no scatter published with it)
ENV_SOURCE = "A320neo windmill relight envelope and 30 s light-up, plausibility.md"
WM_SOURCE = ("windmill referred speed, Walsh & Fletcher chart as digitised in the public "
             "JSBSimTesting notebook (plausibility.md)")

# ------------------------------------------------------------------ calibrated airspeed
# Subsonic compressible pitot-static relations (St Venant; NASA RP-1046, Gracey 1980, eqs. for
# calibrated airspeed and Mach): impact pressure qc = p0 [(1 + 0.2 (Vc/a0)^2)^3.5 - 1] at sea
# level, M = sqrt(5 [(qc/p + 1)^(2/7) - 1]) at the static pressure p. a0 = 661.4788 kt (ISA
# sea-level speed of sound, 340.294 m/s). Valid while M <= 1 (the supersonic pitot formula
# beyond).
A0_KT = 661.4788


def kcas_to_mach(kcas: float, alt_ft: float) -> float:
    """Mach number of a calibrated airspeed (kt) at a pressure altitude (ft)."""
    p, _ = isa(alt_ft)
    qc = P_SL_PSIA * ((1.0 + 0.2 * (kcas / A0_KT) ** 2) ** 3.5 - 1.0)
    return math.sqrt(5.0 * ((qc / p + 1.0) ** (2.0 / 7.0) - 1.0))


def mach_to_kcas(mach: float, alt_ft: float) -> float:
    """Calibrated airspeed (kt) of a Mach number at a pressure altitude (ft)."""
    p, _ = isa(alt_ft)
    qc = p * ((1.0 + 0.2 * mach * mach) ** 3.5 - 1.0)
    return A0_KT * math.sqrt(5.0 * ((qc / P_SL_PSIA + 1.0) ** (2.0 / 7.0) - 1.0))


def envelope_kcas(alt_ft: float) -> float:
    """The published relight envelope's lower speed at an altitude (FL200 itself: 280 kt)."""
    return ENV_LOW_KCAS if alt_ft < ENV_SPLIT_FT else ENV_HIGH_KCAS


def inside_envelope(alt_ft: float, kcas: float) -> bool:
    return kcas > envelope_kcas(alt_ft)


def referred_windmill_pct(mach: float) -> float:
    """N_ref of the generic chart (plausibility.md), % of design speed."""
    return 50.0 * mach if mach <= 0.4 else 20.0 + 33.0 * (mach - 0.4)


# ------------------------------------------------------------------ one relight attempt
def relight(eng, alt_ft: float, kcas: float, quick: bool = False) -> dict:
    """Cut at cruise power, run down to a steady windmill, then fuel and ignition (starter off,
    lever at idle) for RELIGHT_S: the windmill speeds at fuel on, light-up and run times."""
    mach = kcas_to_mach(kcas, alt_ft)
    inp = inputs_at(eng, alt_ft, mach, eng.lever_from_throttle(CRUISE_THROTTLE))
    s, _ = eng.initial_state(inp)
    cut = with_command(inp, lever=eng.lever_from_throttle(0.0), cutoff=True)
    window = int(round(STEADY_WINDOW_S / DT_S))
    n_min = int(round((QUICK_WINDMILL_S if quick else WINDMILL_MIN_S) / DT_S))
    n_max = n_min if quick else int(round(WINDMILL_MAX_S / DT_S))
    hist: list[float] = []
    o = None
    k = 0
    steady = False
    while k < n_max:
        s, d = eng.step(s, cut, DT_S)
        o = outputs(d)
        hist.append(o.n2_pct)
        k += 1
        if k >= n_min and len(hist) > window and abs(hist[-1] - hist[-1 - window]) \
                < STEADY_DN2_PCT:
            steady = True
            break
    wm = o
    t_cut = k * DT_S
    fuel = with_command(cut, cutoff=False, ignition=True, starter=False)
    t_lit = t_run = None
    peak_egt = -math.inf
    for j in range(1, int(round(RELIGHT_S / DT_S)) + 1):
        s, d = eng.step(s, fuel, DT_S)
        o = outputs(d)
        peak_egt = max(peak_egt, float(o.egt_degR))
        if t_lit is None and o.lit:
            t_lit = j * DT_S
        if o.phase == "run":
            t_run = j * DT_S
            break
    fl = inp.flight
    return {"alt_ft": alt_ft, "kcas": kcas, "mach": round(mach, 4),
            "theta2": round(fl.t2_degR / T_SL_DEGR, 4),
            "inside_envelope": inside_envelope(alt_ft, kcas),
            "windmill_s": round(t_cut, 2), "windmill_steady": steady,
            "windmill_phase": wm.phase, "windmill_n1_pct": round(float(wm.n1_pct), 2),
            "windmill_n2_pct": round(float(wm.n2_pct), 2),
            "lightup_s": None if t_lit is None else round(t_lit, 2),
            "run_s": None if t_run is None else round(t_run, 2), "relit": t_run is not None,
            "end_phase": o.phase, "end_n2_pct": round(float(o.n2_pct), 2),
            "peak_egt_degC": round(peak_egt / 1.8 - 273.15, 1)}


def sweep(ctx, model: str) -> list[dict]:
    eng = ctx.engine(ENGINE, model)
    alts, speeds = (QUICK_ALTS_FT, QUICK_KCAS) if ctx.quick else (ALTS_FT, KCAS)
    out = []
    for alt in alts:
        ctx.progress(f"windmill relight {model} {alt:.0f} ft")
        for kcas in speeds:
            out.append(relight(eng, alt, kcas, ctx.quick))
    return out


# ------------------------------------------------------------------ results
def _envelope_band(kcas_max: float, alt_max: float) -> Band:
    """The published envelope as a region over KCAS (x) and altitude (y)."""
    x_hi = max(kcas_max, ENV_HIGH_KCAS + 10.0)
    return Band(f"published relight envelope (A320neo): above {ENV_LOW_KCAS:.0f} kt below "
                f"FL200, {ENV_HIGH_KCAS:.0f} kt above", [0.0, 0.0, 0.0, 0.0],
                [ENV_SPLIT_FT, ENV_SPLIT_FT, alt_max, alt_max],
                [ENV_LOW_KCAS, ENV_HIGH_KCAS, ENV_HIGH_KCAS, x_hi])


def _envelope_result(model: str, pts: list[dict], quick: bool) -> Result:
    ok_pts = [p for p in pts if p["relit"]]
    bad_pts = [p for p in pts if not p["relit"]]
    inside = [p for p in pts if p["inside_envelope"]]
    failed_inside = [p for p in inside if not p["relit"]]
    picture = Plot(f"Windmill relight over the envelope ({model})", "calibrated airspeed KCAS kt",
                   "pressure altitude ft", [
                       Series(name, [p["kcas"] for p in group], [p["alt_ft"] for p in group],
                              points=True)
                       for name, group in ((f"relit within {RELIGHT_S:.0f} s", ok_pts),
                                           (f"no run within {RELIGHT_S:.0f} s", bad_pts))
                       if group],                    # a class with no point has no series
                   [_envelope_band(max(p["kcas"] for p in pts), max(p["alt_ft"] for p in pts))])
    times = Plot(f"Windmill relight: fuel on to run ({model})", "calibrated airspeed KCAS kt",
                 "fuel on to run s", bands=[Band("light-up within 30 s (A320neo)", RELIGHT_S,
                                                 RELIGHT_S)])
    for alt in sorted({p["alt_ft"] for p in pts}):
        row = [p for p in pts if p["alt_ft"] == alt]
        x = [p["kcas"] for p in row]
        times.series.append(Series(f"{alt:,.0f} ft", x, [math.nan if p["run_s"] is None
                                                          else p["run_s"] for p in row]))
    meas = {"inside_relit": f"{len(inside) - len(failed_inside)} of {len(inside)}",
            "failed_inside": [f"{p['alt_ft']:.0f} ft {p['kcas']:.0f} KCAS "
                              + ("lit, not in run" if p["lightup_s"] is not None else "no light-up")
                              for p in failed_inside],
            "inside_lit_up": f"{sum(p['lightup_s'] is not None for p in inside)} of {len(inside)}",
            "outside_relit": f"{sum(p['relit'] for p in pts if not p['inside_envelope'])} of "
                             f"{sum(not p['inside_envelope'] for p in pts)}",
            "points": pts}
    wmax = f"a fixed {QUICK_WINDMILL_S:g} s (quick: not steady)" if quick else \
        f"until N2 moves less than {STEADY_DN2_PCT} % in {STEADY_WINDOW_S:.0f} s " \
        f"({WINDMILL_MIN_S:.0f} to {WINDMILL_MAX_S:.0f} s)"
    return Result(
        f"windmill-relight-envelope-{model}", "Windmill relight envelope",
        f"ISA; throttle {CRUISE_THROTTLE} then cutoff, lever idle; windmill {wmax}; then fuel "
        f"on and ignition, no starter; {len(pts)} points "
        f"{min(p['alt_ft'] for p in pts):,.0f}-{max(p['alt_ft'] for p in pts):,.0f} ft x "
        f"{min(p['kcas'] for p in pts):.0f}-{max(p['kcas'] for p in pts):.0f} KCAS (Mach from "
        f"KCAS: NASA RP-1046); the envelope's ceiling is not published: taken to the grid's top",
        meas, {"inside_relit": f"all ({len(inside)} of {len(inside)})",
               "fuel_on_to_run_s": [0.0, RELIGHT_S],
               "envelope_kcas_above": {"below FL200": ENV_LOW_KCAS, "FL200 and above":
                                       ENV_HIGH_KCAS}},
        f"every point inside the envelope in run within {RELIGHT_S:.0f} s of fuel on (the "
        "source's 'light-up within 30 s' read as reaching run; light-up alone: inside_lit_up); "
        "points outside shown, not judged", ENV_SOURCE, "public", not failed_inside,
        [picture, times], model)


def _speed_result(model: str, pts: list[dict], quick: bool) -> Result:
    rows, ok = [], True
    for p in pts:
        ref = referred_windmill_pct(p["mach"]) * math.sqrt(p["theta2"])
        e1 = p["windmill_n1_pct"] / ref - 1.0
        e2 = p["windmill_n2_pct"] / ref - 1.0
        judged = p["windmill_steady"] and p["windmill_phase"] == "windmill"
        good = abs(e1) <= WM_TOL_FRAC and abs(e2) <= WM_TOL_FRAC
        ok = ok and (good or not judged)
        rows.append({"alt_ft": p["alt_ft"], "kcas": p["kcas"], "mach": p["mach"],
                     "relation_pct": round(ref, 2), "n1_pct": p["windmill_n1_pct"],
                     "n2_pct": p["windmill_n2_pct"], "n1_dev_pct": round(100 * e1, 1),
                     "n2_dev_pct": round(100 * e2, 1), "judged": judged, "within": good})
    judged_rows = [r for r in rows if r["judged"]]
    machs = sorted({p["mach"] for p in pts} | {0.2, 0.4, 1.0})
    m_grid = [i / 50.0 for i in range(int(max(machs) * 50) + 2)]
    plot = Plot(f"Steady windmill speeds, referred ({model})", "flight Mach number -",
                "referred speed N / sqrt(theta2) %", [
                    Series("N1 / sqrt(theta2)", [p["mach"] for p in pts],
                           [p["windmill_n1_pct"] / math.sqrt(p["theta2"]) for p in pts], True),
                    Series("N2 / sqrt(theta2)", [p["mach"] for p in pts],
                           [p["windmill_n2_pct"] / math.sqrt(p["theta2"]) for p in pts], True)],
                [Band(f"generic referred windmill speed +-{WM_TOL_FRAC:.0%}",
                      [referred_windmill_pct(m) * (1 - WM_TOL_FRAC) for m in m_grid],
                      [referred_windmill_pct(m) * (1 + WM_TOL_FRAC) for m in m_grid], m_grid)])
    worst1 = max(rows, key=lambda r: abs(r["n1_dev_pct"]))
    worst2 = max(rows, key=lambda r: abs(r["n2_dev_pct"]))
    meas = {"within": f"{sum(r['within'] for r in judged_rows)} of {len(judged_rows)}",
            "worst_n1": f"{worst1['n1_dev_pct']:+.1f} % at {worst1['alt_ft']:.0f} ft "
                        f"{worst1['kcas']:.0f} KCAS",
            "worst_n2": f"{worst2['n2_dev_pct']:+.1f} % at {worst2['alt_ft']:.0f} ft "
                        f"{worst2['kcas']:.0f} KCAS", "judged": len(judged_rows), "points": rows}
    return Result(
        f"windmill-speed-{model}", "Steady windmill speed against the referred relation",
        "the steady windmills of the relight envelope's points (ISA, fuel off, no starter; "
        "N2 still falls by up to 0.05 %/s when taken: the slowest points' speeds are upper "
        "bounds)"
        + (f"; quick: {QUICK_WINDMILL_S:g} s of windmill, not steady, not judged" if quick
           else ""),
        meas, {"within": f"all, +-{WM_TOL_FRAC:.0%}",
               "n_ref_pct": "50 M for M <= 0.4, 20 + 33 (M - 0.4) above; N = N_ref sqrt(theta2)",
               "examples_pct": {"M0.5 10,000 ft": 23.0, "M0.8 35,000 ft": 31.0}},
        f"N1 and N2 within {WM_TOL_FRAC:.0%} of the relation at every steady point (our band: "
        "the chart is generic, for engines of every kind, and publishes no spread)",
        WM_SOURCE, "public", ok if judged_rows else None, [plot], model)


def run(ctx) -> list[Result]:
    out = []
    for model in ctx.models:
        pts = sweep(ctx, model)
        out.append(_envelope_result(model, pts, ctx.quick))
        out.append(_speed_result(model, pts, ctx.quick))
    return out


TESTS = [QtgTest("windmill", "Windmill relight envelope and windmill speeds", run)]
