"""Issue 13 point 4, autostart: the EEC's sequence driven through a REAL cf6-class start (the
full-range model's low-speed regime, sea level static): a normal start completes without
intervention; each abort (no light-off, hung start, hot start) fuels off, purges, retries and gives
up with the fault; the crew's cutoff always wins; not armed, the crew's controls pass through.
Bands from ../shared/reference/plausibility.md (ground start) and systems.md section 3."""

from __future__ import annotations

import tomllib

import pytest

from conftest import ROOT
from plugin.atmosphere import engine_face
from plugin.config import ConfigError
from plugin.interfaces import NO_FAULTS, Faults, engine_inputs
from plugin.systems.autostart import (AutostartInputs, initial_state, load_autostart, step)

CF6 = ROOT / "engines" / "cf6-class"
PAMB, TAMB = 14.696, 518.67
DT = 1 / 60


@pytest.fixture(scope="module")
def eng():
    from plugin.engines import load_engine
    return load_engine("cf6-class")


@pytest.fixture(scope="module")
def p():
    return load_autostart(CF6)


def degC_to_degR(c: float) -> float:
    return (c + 273.15) * 1.8


def fly(eng, p, until_s, *, psia=50.0, fuel=True, limit_degR=None, crew=None, stop=None,
        faults=NO_FAULTS):
    """Armed autostart with the starter switch held, the engine fed each frame with the
    autostart's outputs of the frame before. crew(t) -> (switch, crew_cutoff) overrides the
    crew's controls; stop(out) ends the flight early. Returns one row per frame:
    (t, autostart outputs, engine outputs)."""
    p2, t2 = engine_face(PAMB, TAMB, 0.0, eng.p.inlet_recovery)
    es, d = eng.initial_state(engine_inputs(0.0, p2, t2, PAMB, cutoff=True), running=False)
    limit = eng.data.start_egt_limit_degR if limit_degR is None else limit_degR
    cutout = eng.data.starter.cutout_pct
    s = initial_state(p)
    starter, ignition, cutoff = False, False, True
    rows, t = [], 0.0
    while t < until_s:
        inp = engine_inputs(0.0, p2, t2, PAMB, starter=starter, ignition=ignition,
                            cutoff=cutoff, start_air_psia=psia, fuel=fuel, faults=faults)
        es, d = eng.step(es, inp, DT)
        t += DT
        switch, crew_cut = crew(t) if crew else (True, False)
        s, out = step(p, s, AutostartInputs(True, switch, crew_cut, False, d.n2_pct,
                                            d.egt_degR, d.lit, d.phase == "run", cutout,
                                            limit), DT)
        starter, ignition, cutoff = out.starter, out.ignition, out.cutoff
        rows.append((t, out, d))
        if stop is not None and stop(out):
            break
    return rows


def events(rows):
    return [(t, o.event) for t, o, _ in rows if o.event]


@pytest.fixture(scope="module")
def normal(eng, p):
    return fly(eng, p, 120.0, stop=lambda o: o.state == "done")


def test_normal_autostart_completes(normal, p):
    rows = normal
    t_end, last, d = rows[-1]
    assert last.state == "done" and not last.fault and last.attempt == 1
    assert d.phase == "run"
    assert t_end <= 90.0                                # real starts: 30-60 s to idle
    i_fuel = next(i for i, (_, o, _) in enumerate(rows) if not o.cutoff)
    n2_fuel = rows[i_fuel][2].n2_pct                    # N2 the EEC saw when it gave fuel
    assert 19.0 <= n2_fuel <= 21.0                      # CF6 video: fuel at 19 %; ours 20 %
    before = rows[:i_fuel]
    assert all(o.starter and o.cutoff and not o.ignition for _, o, _ in before)   # dry motoring
    assert all(o.starter and o.ignition and not o.cutoff for _, o, _ in rows[i_fuel:-1])
    assert [e for _, e in events(rows)] == [last.event] and "complete" in last.event
    assert max(d.egt_degR for _, _, d in rows) < degC_to_degR(750.0)


def test_done_hands_the_controls_back_to_the_crew(p):
    s, out = initial_state(p), None
    inp = AutostartInputs(True, True, False, False, 58.0, 1100.0, True, True, 50.0, 1841.67)
    s, out = step(p, s, inp, DT)            # pressed with the engine already at idle
    assert out.state == "done" and not out.cutoff and out.starter
    s, out = step(p, s, inp._replace(crew_ignition=True, crew_cutoff=True), DT)
    assert out.ignition and out.cutoff      # per crew
    s, out = step(p, s, inp._replace(starter_switch=False), DT)
    assert out.state == "off" and not out.starter


def test_no_lightoff_aborts_purges_retries_and_gives_up(eng, p):
    rows = fly(eng, p, 200.0, fuel=False, stop=lambda o: o.state == "failed")
    ev = events(rows)
    kinds = [e.split(":")[0] for _, e in ev]
    assert kinds == ["autostart abort", "autostart retry", "autostart abort", "autostart failed"]
    assert all("no light-off" in e for _, e in ev)
    t_fuel = next(t for t, o, _ in rows if not o.cutoff)
    assert 10.0 <= ev[0][0] - t_fuel <= 20.0            # no EGT rise within 10-20 s of fuel
    purge = [o for t, o, _ in rows if ev[0][0] <= t < ev[1][0]]
    assert all(o.starter and o.cutoff and not o.ignition for o in purge)   # dry motoring
    assert 25.0 <= ev[1][0] - ev[0][0] <= 35.0          # ~30 s purge
    t, last, d = rows[-1]
    assert last.state == "failed" and last.fault and last.attempt == 2
    assert not last.starter and last.cutoff and not last.ignition
    assert not any(d.lit for _, _, d in rows)


def test_weak_start_air_waits_below_the_lowest_fuel_on_speed(eng, p):
    """24 psia of start air motors the engine to only ~12 % N2: below the EEC's lowest fuel-on
    speed (15 %, PW-AMM) no fuel is given; the start waits for the crew (no abort)."""
    rows = fly(eng, p, 60.0, psia=24.0)
    assert all(o.cutoff and o.state == "motoring" for _, o, _ in rows)
    assert 10.0 < rows[-1][2].n2_pct < p.min_fuel_n2_pct


def test_hung_start_aborts(eng, p):
    """A lean start schedule (the hung-start malfunction's start_fuel_scale,
    engines/cf6-class/malfunctions.toml) on the normal supply: light-off, then N2 stagnates near
    31 % (plausibility: a hung start stagnates, e.g. near 34 % N2): the default hung rule aborts,
    fuel off."""
    scale = tomllib.loads((CF6 / "malfunctions.toml").read_text())["hung-start"][
        "start_fuel_scale"]
    rows = fly(eng, p, 150.0, faults=Faults(start_fuel_scale=scale),
               stop=lambda o: o.state == "purge")
    t, out, d = rows[-1]
    assert out.state == "purge" and "hung start" in out.event
    assert out.cutoff and not out.ignition and out.starter
    assert d.lit and d.n2_pct < 40.0 and d.phase != "run"
    t_light = next(t for t, _, d in rows if d.lit)
    assert t - t_light >= p.hung_time_s


def test_slow_start_is_not_a_hung_start(eng, p):
    """34 psia, a weak supply (28 psia is about the lowest that reaches the 15 % fuel-on
    speed): the start is slow but keeps going, and completes without an abort."""
    rows = fly(eng, p, 240.0, psia=34.0, stop=lambda o: o.state in ("done", "purge"))
    assert rows[-1][1].state == "done", events(rows)


def test_hot_start_aborts_before_the_limit(eng, p):
    """A start limit just below this start's EGT peak (the normal start peaks near 607 C): the
    EEC aborts as the EGT heads for it, fuel off, before it is crossed."""
    limit = degC_to_degR(590.0)
    rows = fly(eng, p, 120.0, limit_degR=limit, stop=lambda o: o.state == "purge")
    t, out, d = rows[-1]
    assert out.state == "purge" and "hot start" in out.event
    assert out.cutoff and not out.ignition
    assert max(d.egt_degR for _, _, d in rows) < limit
    assert d.egt_degR >= limit - p.hot_watch_degR


def test_crew_cutoff_always_wins(eng, p, normal):
    # the lever at cutoff from the start: the EEC motors and never gives fuel
    rows = fly(eng, p, 40.0, crew=lambda t: (True, True))
    assert all(o.cutoff for _, o, _ in rows) and rows[-1][1].state == "motoring"
    # the lever to cutoff 2 s after the EEC gave fuel: fuel off at once and from then on
    t_fuel = next(t for t, o, _ in normal if not o.cutoff)
    rows = fly(eng, p, t_fuel + 20.0, crew=lambda t: (True, t >= t_fuel + 2.0))
    after = [(o, d) for t, o, d in rows if t >= t_fuel + 2.0]
    assert all(o.cutoff for o, _ in after)
    assert after[0][0].event and after[-1][0].state == "motoring"
    assert after[-1][1].phase != "run" and not after[-1][1].lit


def _synthetic(p, n2, egt, lit, idle=False, **kw):
    return AutostartInputs(kw.get("armed", True), kw.get("switch", True),
                           kw.get("crew_cutoff", False), kw.get("crew_ignition", False),
                           n2, egt, lit, idle, 50.0, kw.get("limit", 1841.67))


def test_not_armed_passes_the_crew_controls_through(p):
    s = initial_state(p)
    for sw in (False, True):
        for ign in (False, True):
            for cut in (False, True):
                inp = _synthetic(p, 25.0, 600.0, False, armed=False, switch=sw,
                                 crew_ignition=ign, crew_cutoff=cut)
                s, out = step(p, s, inp, DT)
                assert (out.starter, out.ignition, out.cutoff) == (sw, ign, cut)
                assert out.state == "off" and not out.fault and out.event == ""


def test_disarm_or_release_stops_the_sequence(p):
    for change in (dict(armed=False), dict(switch=False)):
        s = initial_state(p)
        for _ in range(30):
            s, out = step(p, s, _synthetic(p, 10.0, 540.0, False), DT)
        assert out.state == "motoring" and out.cutoff
        s, out = step(p, s, _synthetic(p, 10.0, 540.0, False, crew_ignition=True, **change),
                      DT)
        assert out.state == "off" and out.event
        assert out.starter == change.get("switch", True) and out.ignition
        # disarmed: the crew's fuel lever; still armed, the EEC holds the fuel of an unlit engine
        assert out.cutoff == ("switch" in change)


def test_sequence_timing_does_not_depend_on_the_step(p):
    """A dry engine held at 22 % N2: the abort, retry and give-up times at 120 Hz and at 2 Hz."""
    def times(dt):
        s, t, out, ev = initial_state(p), 0.0, None, []
        while t < 200.0:
            s, out = step(p, s, _synthetic(p, 22.0, 540.0, False), dt)
            t += dt
            if out.event:
                ev.append(t)
        return ev, out
    fine, out_f = times(1 / 120)
    coarse, out_c = times(0.5)
    assert len(fine) == len(coarse) == 4
    # each change of state takes effect on a frame: a few coarse frames at most
    assert all(abs(a - b) <= 3 * 0.5 for a, b in zip(fine, coarse)), (fine, coarse)
    assert out_f.state == out_c.state == "failed"


def test_failed_clears_when_the_crew_releases_the_switch(p):
    s = initial_state(p)
    for _ in range(int(150 / 0.1)):
        s, out = step(p, s, _synthetic(p, 22.0, 540.0, False), 0.1)
    assert out.state == "failed" and out.fault and not out.starter
    s, out = step(p, s, _synthetic(p, 22.0, 540.0, False), 0.1)
    assert out.fault and out.event == ""                 # the alert stays while held
    s, out = step(p, s, _synthetic(p, 22.0, 540.0, False, switch=False), 0.1)
    assert out.state == "off" and not out.fault


def test_starter_reengages_only_on_a_slow_spool(p):
    """A hot start caught above the cut-out: in the purge the starter is dropped (releasing the
    engine's cut-out latch) and engaged again only below 20 % N2."""
    s = initial_state(p)
    s, out = step(p, s, _synthetic(p, 25.0, 540.0, False), 0.1)       # fuel at once (>= 20 %)
    assert out.state == "fuel"
    s, out = step(p, s, _synthetic(p, 52.0, 1400.0, True), 0.1)
    s, out = step(p, s, _synthetic(p, 52.0, 1850.0, True), 0.1)        # past the limit
    assert out.state == "purge" and "hot start" in out.event and not out.starter
    s, out = step(p, s, _synthetic(p, 30.0, 1000.0, False), 0.1)
    assert not out.starter
    s, out = step(p, s, _synthetic(p, 19.0, 800.0, False), 0.1)
    assert out.starter


def test_no_autostart_file_and_bad_data(tmp_path, p):
    assert load_autostart(ROOT / "engines" / "gexx") is None
    text = (CF6 / "autostart.toml").read_text()
    for old, new, key in [("purge_s = 30.0", "purge_s = -5.0", "autostart.purge_s"),
                          ("max_attempts = 2", "max_attempts = 1.5", "autostart.max_attempts"),
                          ("hung_time_s = 10.0", "", "autostart.hung_time_s"),
                          ("min_fuel_n2_pct = 15.0", "min_fuel_n2_pct = 30.0",
                           "autostart.min_fuel_n2_pct")]:
        assert old in text
        (tmp_path / "autostart.toml").write_text(text.replace(old, new, 1))
        with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
            load_autostart(tmp_path)
    (tmp_path / "autostart.toml").write_text(text + "\n[extra]\nx = 1\n")
    with pytest.raises(ConfigError, match="extra"):
        load_autostart(tmp_path)
