"""Engine start and idle readings (14 CFR Part 60 Attachment 3) and the rundown, against the public
start timeline; the sub-idle figures scripts/regimes_report.py prints come from here too.

Part 60 has no objective start tolerance for aeroplanes; its helicopter tables serve as the
template (plausibility.md): light-off time +-10 % or +-1 s, fuel flow +-10 %, N2 +-5 %, EGT
+-30 C; steady idle: fuel flow +-5 %, N2 +-2 %, EGT +-20 C. The figures they are applied to:
- light-up about 20 s after the fuel control switch goes to RUN, fuel flow about 227 kg/h (500
  pph) before light-up (PW4000 / 747-400 start profile, systems.md section 3);
- stable idle 30-60 s after the starter (plausibility.md, ground start);
- start EGT peak about 600 C (B747-8 report, plausibility.md), below the 750 C start limit
  (ratings.md 1.1);
- ground idle N2 62-65 % (a CF6-80C2's, issue 17; ratings.md section 2: CF6-80C2D1F about 65 %,
  above the CF6 / 747 minimum idle of 61.6 %); ground idle fuel flow below the ICAO 7 % idle
  point, 1,627 pph (ratings.md section 2, an upper bound).
"""

from __future__ import annotations

from . import Band, Plot, QtgTest, Result, Series
from .runs import degC, first_time, fly, inputs_at

ENGINE = "cf6-class"
FUEL_AT_N2_PCT = 20.0          # the main job's procedure (scripts/b747p_cold_start_takeoff.xml)
LIGHT_UP_S, LIGHT_UP_TOL = 20.0, (0.10, 1.0)
FF_BEFORE_LIGHT_UP_PPH, FF_TOL = 500.0, 0.10
IDLE_AFTER_S = (30.0, 60.0)
PEAK_EGT_C, EGT_TOL_C = 600.0, 30.0
START_LIMIT_C = 750.0
IDLE_N2_BAND_PCT = (62.0, 65.0)
ICAO_IDLE_PPH = 1627.0


def ground_start(eng, until_s: float = 120.0, fuel_at_n2_pct: float | None = FUEL_AT_N2_PCT,
                 fuel_at_s: float = 10.0, dt_s: float = 0.02):
    """Sea level static, starter and ignition at 0 s, fuel when N2 passes fuel_at_n2_pct (or at
    fuel_at_s when None): the trace and its figures."""
    inp = inputs_at(eng, 0.0, 0.0, eng.lever_range[0], cutoff=True, starter=True, ignition=True)
    if fuel_at_n2_pct is None:
        t_fuel = fuel_at_s
    else:                                   # crank first to find when N2 passes the threshold
        crank = fly(eng, inp, [], 60.0, running=False, dt_s=dt_s)
        t_fuel = first_time(crank, lambda o: o.n2_pct >= fuel_at_n2_pct)
        if t_fuel is None:
            t_fuel = 60.0
    rows = fly(eng, inp, [(t_fuel, dict(cutoff=False))], until_s, running=False, dt_s=dt_s)
    return rows, start_figures(rows, t_fuel)


def _r(v: float, n: int) -> float:
    """A plain float rounded (model outputs may be numpy scalars)."""
    return round(float(v), n)


def start_figures(rows, t_fuel: float) -> dict:
    t_lit = first_time(rows, lambda o: o.lit, t_fuel)
    cut = next((t2 for (t1, a), (t2, b) in zip(rows, rows[1:])
                if a.starter_engaged and not b.starter_engaged), None)
    idle = rows[-1][1]
    t_idle = next((t for i, (t, o) in enumerate(rows)
                   if all(abs(q.n2_pct - idle.n2_pct) <= 0.01 * idle.n2_pct
                          for _, q in rows[i:])), None)
    ff_before = max((o.fuel_flow_pph for t, o in rows if t_fuel <= t < (t_lit or t_fuel)),
                    default=0.0)
    return {"fuel_on_s": _r(t_fuel, 2),
            "light_up_after_fuel_s": None if t_lit is None else _r(t_lit - t_fuel, 2),
            "fuel_flow_before_light_up_pph": _r(ff_before, 1),
            "starter_cutout_s": None if cut is None else _r(cut, 2),
            "stable_idle_after_starter_s": None if t_idle is None else _r(t_idle, 2),
            "peak_egt_C": _r(max(degC(o.egt_degR) for _, o in rows), 1),
            "idle_n1_pct": _r(idle.n1_pct, 2), "idle_n2_pct": _r(idle.n2_pct, 2),
            "idle_egt_C": _r(degC(idle.egt_degR), 1),
            "idle_fuel_flow_pph": _r(idle.fuel_flow_pph, 1),
            "idle_thrust_lbf": _r(idle.thrust_lbf, 1)}


def rundown_s(eng, to_n2_pct: float = 5.0) -> float | None:
    """Idle to to_n2_pct after fuel cut-off at sea level static (s after the cut)."""
    rows = fly(eng, inputs_at(eng, 0.0, 0.0, eng.lever_range[0]), [(1.0, dict(cutoff=True))],
               160.0, dt_s=0.02)
    t = first_time(rows, lambda o: o.n2_pct < to_n2_pct, 1.0)
    return None if t is None else t - 1.0


def _judge(f: dict) -> dict:
    """Each figure against its reference: True / False (None where not measured)."""
    def near(v, ref, frac, abs_=0.0):
        return None if v is None else abs(v - ref) <= max(frac * ref, abs_)
    lo, hi = IDLE_AFTER_S
    t_idle = f["stable_idle_after_starter_s"]
    v = {
        "light_up_after_fuel_s": near(f["light_up_after_fuel_s"], LIGHT_UP_S, *LIGHT_UP_TOL),
        "fuel_flow_before_light_up_pph": near(f["fuel_flow_before_light_up_pph"],
                                              FF_BEFORE_LIGHT_UP_PPH, FF_TOL),
        "stable_idle_after_starter_s": None if t_idle is None else lo <= t_idle <= hi,
        "peak_egt_C": near(f["peak_egt_C"], PEAK_EGT_C, 0.0, EGT_TOL_C)
        and f["peak_egt_C"] < START_LIMIT_C,
        "idle_n2_pct": IDLE_N2_BAND_PCT[0] <= f["idle_n2_pct"] <= IDLE_N2_BAND_PCT[1],
        "idle_fuel_flow_pph": f["idle_fuel_flow_pph"] < ICAO_IDLE_PPH,
    }
    return {k: None if x is None else bool(x) for k, x in v.items()}


REFERENCE = {"light_up_after_fuel_s": LIGHT_UP_S,
             "fuel_flow_before_light_up_pph": FF_BEFORE_LIGHT_UP_PPH,
             "stable_idle_after_starter_s": list(IDLE_AFTER_S), "peak_egt_C": PEAK_EGT_C,
             "idle_n2_pct": list(IDLE_N2_BAND_PCT), "idle_fuel_flow_pph": [0.0, ICAO_IDLE_PPH]}


def run(ctx) -> list[Result]:
    out = []
    for model in ctx.models:
        ctx.progress(f"ground start {model}")
        eng = ctx.engine(ENGINE, model)
        rows, f = ground_start(eng, 90.0 if ctx.quick else 120.0)
        verdicts = _judge(f)
        measured = dict(f, verdicts=verdicts)
        out.append(Result(
            f"start-ground-{model}", "Engine start and idle readings (Part 60 Attachment 3)",
            f"sea level static, ISA; starter and ignition at 0 s, fuel at {FUEL_AT_N2_PCT:g} % N2 "
            f"(the main job's procedure), throttle idle",
            measured, REFERENCE,
            "light-up +-10 % or +-1 s; fuel flow +-10 %; EGT +-30 C and below the 750 C start "
            "limit; stable idle within 30-60 s; idle N2 62-65 %; idle fuel flow below the ICAO "
            "7 % idle point (Part 60 helicopter tables as the template)",
            "systems.md section 3 (PW4000 / 747-400 start profile); plausibility.md (ground "
            "start, Part 60 helicopter template); ratings.md 1.1 and 2 (start EGT limit, minimum "
            "idle, ICAO idle point)", "public", all(v is True for v in verdicts.values()),
            _plots(rows, f), model))
    return out


def _plots(rows, f: dict) -> list[Plot]:
    t = [r[0] for r in rows]
    speeds = Plot("Ground start: spool speeds", "time s", "speed %",
                  [Series("N2", t, [o.n2_pct for _, o in rows]),
                   Series("N1", t, [o.n1_pct for _, o in rows])],
                  [Band("CF6-80C2 ground idle N2 62-65 %", *IDLE_N2_BAND_PCT)])
    egt = Plot("Ground start: EGT", "time s", "EGT C",
               [Series("EGT", t, [degC(o.egt_degR) for _, o in rows])],
               [Band("start peak about 600 C +-30 C", PEAK_EGT_C - EGT_TOL_C,
                     PEAK_EGT_C + EGT_TOL_C),
                Band("start limit 750 C", START_LIMIT_C, START_LIMIT_C)])
    ff = Plot("Ground start: fuel flow", "time s", "fuel flow pph",
              [Series("fuel flow", t, [o.fuel_flow_pph for _, o in rows])],
              [Band("before light-up about 500 pph +-10 %", 0.9 * FF_BEFORE_LIGHT_UP_PPH,
                    1.1 * FF_BEFORE_LIGHT_UP_PPH),
               Band("ICAO 7 % idle point (upper bound)", ICAO_IDLE_PPH, ICAO_IDLE_PPH)])
    return [speeds, egt, ff]


TESTS = [QtgTest("start-ground", "Engine start and idle readings", run)]
