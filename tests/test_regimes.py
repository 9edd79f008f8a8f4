"""Issue 4 acceptance: start, windmill, rundown and relight of both aerothermo engines, each run
through the engine command line (python -m plugin engine ... --csv -). Bands from
../shared/reference/plausibility.md."""

from __future__ import annotations

import math

import pytest

from conftest import csv_rows, cli

# per engine: the idle lever, the start-air pressure that makes it hang, the one that starts it
ENGINES = {
    "gexx": dict(idle=["pla=70"], hung_air="32", spools=1),
    "cf6-class": dict(idle=["throttle=0"], hung_air="28", spools=2),
}


def fly(engine: str, *args: str, init: str = "off", until: float = 120.0, every: int = 5,
        alt: float | None = None, mach: float | None = None) -> list[dict]:
    cmd = ["engine", engine, "--init", init, "--until", str(until), "--every", str(every),
           "--csv", "-", "--dt", "0.02"]
    if alt is not None:
        cmd += ["--alt-ft", str(alt), "--mach", str(mach)]
    proc = cli(*cmd, *args)
    rows = csv_rows(proc.stdout)
    for r in rows:
        for k in ("time_s", "n1_pct", "n2_pct", "thrust_lbf", "fuel_flow_pph", "egt_degR",
                  "starter_engaged", "lit"):
            r[k] = float(r[k])
    return rows


def limits(engine: str):
    from plugin.engines import load_engine
    m = load_engine(engine)
    return m.data.start_egt_limit_degR, m.data.starter.cutout_pct


def ground_start(engine: str, *extra: str, fuel_at: float = 10.0, until: float = 120.0,
                 every: int = 5):
    idle = ENGINES[engine]["idle"]
    return fly(engine, "--at", "0", *idle, "starter=1", "ignition=1", *extra,
               "--at", str(fuel_at), "cutoff=0", until=until, every=every)


@pytest.fixture(scope="module", params=list(ENGINES))
def engine(request):
    return request.param


@pytest.fixture(scope="module")
def start_rows(engine):
    return ground_start(engine, every=1)


def test_ground_start(engine, start_rows):
    rows = start_rows
    egt_limit, cutout = limits(engine)
    egt_fuel_on = next(r["egt_degR"] for r in rows if r["time_s"] >= 10.0)
    light = next(r for r in rows if r["egt_degR"] > egt_fuel_on + 100.0)
    assert light["time_s"] - 10.0 <= 10.0, f"light-off at {light['time_s']} s"
    assert all(r["lit"] == 0 for r in rows if r["time_s"] < 10.0)
    # cut-out: the starter disengages by itself at the cut-out speed
    i_cut = next(i for i, r in enumerate(rows) if i and rows[i - 1]["starter_engaged"] == 1
                 and r["starter_engaged"] == 0)
    assert abs(rows[i_cut]["n2_pct"] - cutout) < 1.5, rows[i_cut]
    assert all(r["starter_engaged"] == 0 for r in rows[i_cut:])
    # stable idle 25 to 90 s after starter on
    n_idle = rows[-1]["n2_pct"]
    t_idle = next(r["time_s"] for i, r in enumerate(rows)
                  if all(abs(q["n2_pct"] - n_idle) <= 0.01 * n_idle for q in rows[i:]))
    assert 25.0 <= t_idle <= 90.0, t_idle
    assert rows[-1]["phase"] == "run"
    peak = max(r["egt_degR"] for r in rows)
    assert rows[-1]["egt_degR"] < peak < egt_limit


def test_start_has_no_jump_at_the_hand_over(engine, start_rows):
    """Crossing from the low-speed model to the running engine (and the steps after it, while
    the running engine's control and balance take over) moves no output by more than 3 % of its
    value in one 0.02 s step, and the speed by no more than 0.2 % of its range."""
    rows = start_rows
    i = next(i for i, r in enumerate(rows) if r["phase"] == "run")
    for a, b in zip(rows[i - 1:i + 25], rows[i:i + 26]):
        assert abs(b["n2_pct"] - a["n2_pct"]) <= 0.2
        for key in ("fuel_flow_pph", "egt_degR", "thrust_lbf"):
            assert abs(b[key] - a[key]) <= 0.03 * abs(a[key]), (key, a[key], b[key])


def test_no_lightoff_without_ignition(engine):
    rows = fly(engine, "--at", "0", *ENGINES[engine]["idle"], "starter=1",
               "--at", "10", "cutoff=0", until=60.0)
    _, cutout = limits(engine)
    assert all(r["lit"] == 0 for r in rows)
    assert max(r["egt_degR"] for r in rows) - rows[0]["egt_degR"] < 30.0
    n50 = next(r["n2_pct"] for r in rows if r["time_s"] >= 50.0)
    assert abs(rows[-1]["n2_pct"] - n50) < 0.5          # held at the motoring speed
    assert 10.0 < rows[-1]["n2_pct"] < cutout
    assert {r["phase"] for r in rows if r["time_s"] > 12} == {"crank"}


def test_hung_start_on_low_start_air(engine):
    air = ENGINES[engine]["hung_air"]
    rows = ground_start(engine, f"start_air_psia={air}", until=140.0)
    n_idle = float(limits(engine)[1])       # stays below the cut-out speed, let alone idle
    late = [r for r in rows if r["time_s"] >= 80.0]
    assert all(r["lit"] == 1 and r["starter_engaged"] == 1 for r in late)
    assert max(r["n2_pct"] for r in late) < n_idle
    n_80, n_140 = late[0]["n2_pct"], late[-1]["n2_pct"]
    assert n_140 - n_80 < 6.0, (n_80, n_140)             # stagnates over 60 s
    assert late[-1]["egt_degR"] > late[0]["egt_degR"]    # EGT creeps up
    assert all(r["phase"] == "start" for r in late)


def test_hot_start_when_fuel_comes_too_early(engine):
    """Fuel and ignition with the starter at rest, on a weak start-air supply (35 psia, 20 psig):
    the flame lights in very little air and the EGT overshoots the start limit."""
    egt_limit, _ = limits(engine)
    rows = fly(engine, "--at", "0", *ENGINES[engine]["idle"], "starter=1", "ignition=1",
               "cutoff=0", "start_air_psia=35", until=60.0)
    assert max(r["egt_degR"] for r in rows) > egt_limit
    assert all(math.isfinite(r[k]) for r in rows for k in ("n2_pct", "egt_degR", "thrust_lbf"))


def test_rundown_after_cutoff(engine):
    rows = fly(engine, "--at", "0", *ENGINES[engine]["idle"], "--at", "1", "cutoff=1",
               init="running", until=160.0)
    after = [r for r in rows if r["time_s"] >= 1.0]
    below = next(r["time_s"] for r in after if r["n2_pct"] < 5.0) - 1.0
    assert 20.0 <= below <= 150.0, below
    assert all(b["n2_pct"] <= a["n2_pct"] + 1e-9 for a, b in zip(after, after[1:]))
    assert {r["phase"] for r in after[5:]} <= {"rundown", "off"}


def referred_windmill_pct(mach: float, t2_degR: float) -> float:
    n_ref = 50.0 * mach if mach <= 0.4 else 20.0 + 33.0 * (mach - 0.4)
    return n_ref * math.sqrt(t2_degR / 518.67)


@pytest.mark.parametrize("alt,mach", [(35000, 0.80), (10000, 0.50)])
def test_windmill_speed(engine, alt, mach):
    rows = fly(engine, "--at", "0", *ENGINES[engine]["idle"], "--at", "0.5", "cutoff=1",
               init="running", until=120.0, alt=alt, mach=mach)
    ref = referred_windmill_pct(mach, float(rows[-1]["t2_degR"]))
    n1 = rows[-1]["n1_pct"]
    assert rows[-1]["phase"] == "windmill"
    assert abs(n1 - ref) <= 0.4 * ref, (n1, ref)
    assert abs(n1 - next(r["n1_pct"] for r in rows if r["time_s"] >= 100)) < 0.5   # settled
    assert rows[-1]["thrust_lbf"] < 0.0                  # a windmilling engine is drag


def test_windmill_bounded_in_a_dive(engine):
    rows = fly(engine, "--at", "0", *ENGINES[engine]["idle"], "--at", "0.5", "cutoff=1",
               init="running", until=90.0, alt=10000, mach=0.95)
    wm = [r for r in rows if r["phase"] == "windmill" and r["time_s"] >= 30.0]   # spun down
    assert wm and max(max(r["n1_pct"], r["n2_pct"]) for r in wm) < 60.0


@pytest.mark.parametrize("alt,mach,starter,relights", [
    (20000, 0.75, False, True), (35000, 0.45, False, False), (15000, 0.45, True, True)])
@pytest.mark.slow
def test_relight(engine, alt, mach, starter, relights):
    cmd = ["cutoff=0", "ignition=1"] + (["starter=1"] if starter else [])
    rows = fly(engine, "--at", "0", *ENGINES[engine]["idle"], "--at", "0.5", "cutoff=1",
               "--at", "60.5", *cmd, init="running", until=150.5, alt=alt, mach=mach)
    before = [r for r in rows if 10.0 <= r["time_s"] < 60.5]
    assert all(r["lit"] == 0 for r in before)
    assert before[-1]["phase"] == "windmill"
    after = [r for r in rows if r["time_s"] >= 60.5]
    if relights:
        assert after[-1]["phase"] == "run"
        assert any(r["phase"] == "run" for r in after if r["time_s"] <= 60.5 + 90.0)
    else:
        assert all(r["lit"] == 0 for r in after)
        assert after[-1]["phase"] == "lightoff"


@pytest.mark.slow
def test_parameter_sweep_is_finite(engine):
    """Starts at rest over a grid of start-air pressures, altitudes and Mach numbers, and shut-
    downs from idle there: every output finite, no exception (the model never raises)."""
    from plugin.atmosphere import flight_condition
    from plugin.engines import load_engine
    from plugin.interfaces import engine_inputs, with_command
    m = load_engine(engine)
    lo, _ = m.lever_range
    for alt in (0.0, 20000.0, 40000.0):
        for mach in (0.0, 0.5, 0.9):
            fc = flight_condition(alt, mach, 0.0, m.p.inlet_recovery)
            base = engine_inputs(lo, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach)
            base, _ = m.clamp_inputs(base)
            for air in (0.0, 20.0, 35.0, 50.0, 80.0):
                inp = with_command(base, starter=True, ignition=True, cutoff=True)._replace(
                    supply=base.supply._replace(start_air_psia=air))
                s, o = m.initial_state(inp, running=False)
                for k in range(400):
                    if k == 100:
                        inp = with_command(inp, cutoff=False)
                    s, o = m.step(s, inp, 0.05)
                    vals = (o.n1_pct, o.n2_pct, o.thrust_lbf, o.fuel_flow_pph, o.egt_degR)
                    assert all(math.isfinite(v) for v in vals), (alt, mach, air, k, o)


@pytest.mark.slow
@pytest.mark.parametrize("model", ["aerothermo", "tf"])
def test_a_dry_tank_is_a_cutoff(engine, model):
    """No fuel from the feed tank (supply.fuel False) with the fuel lever open behaves exactly as
    the fuel lever at cutoff: the flame goes out, the engine runs down to windmill; when the tank
    gives fuel again, ignition on, it relights as a windmill relight does (in process)."""
    if model == "tf" and engine != "cf6-class":
        pytest.skip("transfer-function models are generated for turbofans")
    from plugin.atmosphere import flight_condition
    from plugin.engines import load_engine
    from plugin.interfaces import engine_inputs, with_command
    m = load_engine(engine, model=model)
    fc = flight_condition(20000.0, 0.75, 0.0, m.p.inlet_recovery)
    base = engine_inputs(m.lever_range[0], fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s,
                         fc.mach)
    dry = base._replace(supply=base.supply._replace(fuel=False))
    relight = with_command(base, ignition=True)
    runs = []
    for off in (with_command(base, cutoff=True), dry):
        s, o = m.initial_state(base)
        trace = []
        for k in range(int(150.0 / 0.05)):
            t = k * 0.05
            inp = base if t < 0.5 else off if t < 60.5 else relight
            s, o = m.step(s, inp, 0.05)
            trace.append((o.phase, o.lit, o.n2_pct, o.fuel_flow_pph, o.thrust_lbf))
        runs.append(trace)
    cut, tank = runs
    assert tank == cut
    at_60 = tank[int(60.0 / 0.05)]
    assert at_60[0] == "windmill" and not at_60[1] and at_60[3] == 0.0
    assert tank[-1][0] == "run"
