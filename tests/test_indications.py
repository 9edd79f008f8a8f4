"""Cockpit indications (plugin/systems/indications.py): sensor lags against the reference bands
(issue 13: indicated EGT lags true EGT in a slam by 0.5-3 s, fuel flow by about 2 s, the truth
unchanged), vibration from imbalance, and each EICAS alert with its hysteresis and delay."""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import pytest

from plugin.config import ConfigError
from plugin.systems.indications import (Alerts, IndicationInputs, Indicated, alerts, egt_tau_s,
                                        indicated, initial_state, load_indications, step)
from plugin.units import degC_to_degR

ROOT = Path(__file__).resolve().parent.parent
ENGINES = ROOT / "engines"
DT = 1.0 / 120.0


@pytest.fixture(scope="module")
def p():
    return load_indications(ENGINES / "cf6-class")


def idle(**kw) -> IndicationInputs:
    """cf6-class at ground idle, healthy, sea-level static (the model's figures)."""
    base = dict(n1_pct=31.9, n2_pct=58.0, egt_degR=degC_to_degR(339.0), fuel_flow_pph=1500.0,
                p3_psia=58.0, oil_pressure_psid=30.0, oil_temperature_degR=degC_to_degR(80.0),
                oil_quantity_qt=19.0, oil_filter_bypass=False, reverser_locked=True,
                reverser_deployed=False, start_valve_open=False, in_flight=False, fuel_on=True,
                starting=False, autostart_fault=False)
    base.update(kw)
    return IndicationInputs(**base)


def takeoff(**kw) -> IndicationInputs:
    base = dict(n1_pct=100.0, n2_pct=100.0, egt_degR=degC_to_degR(800.0), fuel_flow_pph=19500.0,
                p3_psia=439.0, oil_pressure_psid=80.0, oil_temperature_degR=degC_to_degR(110.0))
    base.update(kw)
    return idle(**base)


def run(p, s, inp_of_t, t_end, dt=DT, t0=0.0):
    """Steps from t0 to t_end with inputs inp_of_t(t) (t at the end of each step); returns the
    last state and the list of (t, Indicated, Alerts)."""
    out = []
    n = round((t_end - t0) / dt)
    for i in range(1, n + 1):
        t = t0 + i * dt
        s, ind, al = step(p, s, inp_of_t(t), dt)
        out.append((t, ind, al))
    return s, out


def t63(trace, field, y0, y1):
    """First time the indicated field has covered 63.2 % of the change y0 -> y1."""
    target = y0 + 0.632 * (y1 - y0)
    for t, ind, _ in trace:
        if (getattr(ind, field) - target) * (y1 - y0) >= 0.0:
            return t
    raise AssertionError(f"{field} never reached 63 % of its step")


def first(trace, alert):
    for t, _, al in trace:
        if getattr(al, alert):
            return t
    return None


NO_ALERT = Alerts(*([False] * len(Alerts._fields)))


# ----------------------------------------------------------------------------- sensor lags
def test_egt_probe_time_constant_follows_gas_flow(p):
    """tau ~ (P3_ref/P3)^k: 0.5-1 s at take-off flow, 2-3 s at idle, capped at no flow."""
    assert 0.5 <= egt_tau_s(p, 439.0) <= 1.0
    assert 2.0 <= egt_tau_s(p, 58.0) <= 3.0
    assert egt_tau_s(p, 0.0) == pytest.approx(p.egt.tau_max_s)
    assert egt_tau_s(p, 5.0) <= 3.0 + 1e-9
    assert egt_tau_s(p, 200.0) < egt_tau_s(p, 100.0)


def test_indicated_egt_lags_true_egt_in_a_slam(p):
    """Issue 13 acceptance: true EGT steps 340 -> 800 C while P3 goes 58 -> 439 psia over 2 s;
    the thermocouple reaches 63 % of the change after 0.5-3 s."""
    e0, e1 = degC_to_degR(340.0), degC_to_degR(800.0)
    s = initial_state(p, idle(egt_degR=e0))

    def slam(t):
        return takeoff(egt_degR=e1, p3_psia=58.0 + (439.0 - 58.0) * min(t / 2.0, 1.0))
    _, tr = run(p, s, slam, 10.0)
    t = t63(tr, "egt_degR", e0, e1)
    assert 0.5 <= t <= 3.0, t
    # it lags: a tenth of a second in, the indication has barely moved
    assert tr[11][1].egt_degR < e0 + 0.15 * (e1 - e0)
    assert tr[-1][1].egt_degR == pytest.approx(e1, abs=0.1)


def test_indicated_fuel_flow_lags_by_about_two_seconds(p):
    s = initial_state(p, idle())
    _, tr = run(p, s, lambda t: idle(fuel_flow_pph=19500.0), 10.0)
    assert 1.5 <= t63(tr, "fuel_flow_pph", 1500.0, 19500.0) <= 2.5


@pytest.mark.parametrize("field, y1, lo, hi", [
    ("n1_pct", 100.0, 0.0, 0.3),                # nearly instantaneous
    ("n2_pct", 100.0, 0.0, 0.3),
    ("oil_pressure_psid", 80.0, 0.2, 1.0),      # transducer ~0.5 s
    ("oil_temperature_degR", degC_to_degR(120.0), 5.0, 10.0),   # probe 5-10 s
    ("oil_quantity_qt", 15.0, 10.0, 30.0),      # damped float 10-30 s
])
def test_other_sensor_lags(p, field, y1, lo, hi):
    s = initial_state(p, idle())
    y0 = getattr(idle(), field)
    _, tr = run(p, s, lambda t: idle(**{field: y1}), 60.0, dt=1.0 / 60.0)
    assert lo <= t63(tr, field, y0, y1) <= hi


def test_the_truth_is_never_modified(p):
    """Indications settle on the inputs; the inputs record is left as it was."""
    for inp in (idle(), takeoff()):
        copy = IndicationInputs(*inp)
        s = initial_state(p, inp)
        ind0 = indicated(p, s)
        s, tr = run(p, s, lambda t: inp, 30.0, dt=1.0 / 20.0)
        assert inp == copy
        for ind in (ind0, tr[-1][1]):
            assert ind.n1_pct == inp.n1_pct and ind.n2_pct == inp.n2_pct
            assert ind.egt_degR == pytest.approx(inp.egt_degR, rel=1e-12)
            assert ind.fuel_flow_pph == pytest.approx(inp.fuel_flow_pph, rel=1e-12)
            assert ind.oil_pressure_psid == pytest.approx(inp.oil_pressure_psid, rel=1e-12)
            assert ind.oil_temperature_degR == pytest.approx(inp.oil_temperature_degR,
                                                             rel=1e-12)
            assert ind.oil_quantity_qt == pytest.approx(inp.oil_quantity_qt, rel=1e-12)
            assert ind.egt_max_degR == pytest.approx(inp.egt_degR, rel=1e-12)


def test_healthy_steady_state_has_no_alert(p):
    for inp in (idle(), takeoff(), takeoff(in_flight=True), idle(in_flight=True, n2_pct=70.0)):
        s = initial_state(p, inp)
        assert alerts(s, inp) == NO_ALERT
        s, tr = run(p, s, lambda t: inp, 60.0, dt=0.5)
        assert all(al == NO_ALERT for _, _, al in tr)


def test_step_of_zero_gives_the_initial_records(p):
    inp = takeoff(imbalance_n1=1.0)
    s0 = initial_state(p, inp)
    s1, ind, al = step(p, s0, inp, 0.0)
    assert s1 == s0 and ind == indicated(p, s0) and al == alerts(s0, inp)


def test_independent_of_the_step_size(p):
    """The same steps of the truth at 120 Hz, 20 Hz and 1 Hz give the same indications."""
    s0 = initial_state(p, idle())
    slam = takeoff(imbalance_n1=2.0, oil_quantity_qt=15.0)
    traces = {}
    for dt in (1.0 / 120.0, 1.0 / 20.0, 1.0):
        _, tr = run(p, s0, lambda t: slam, 30.0, dt=dt)
        traces[dt] = {round(t, 6): ind for t, ind, _ in tr}
    for t in (1.0, 2.0, 5.0, 30.0):
        ref = traces[1.0 / 120.0][t]
        for dt in (1.0 / 20.0, 1.0):
            for a, b in zip(ref, traces[dt][t]):
                assert b == pytest.approx(a, rel=1e-9, abs=1e-9)
    # and with the slam's P3 ramp the EGT stays close (tau is taken at each step's end)
    e0, e1 = degC_to_degR(340.0), degC_to_degR(800.0)

    def ramp(t):
        return takeoff(egt_degR=e1, p3_psia=58.0 + (439.0 - 58.0) * min(t / 2.0, 1.0))
    ends = []
    for dt in (1.0 / 120.0, 1.0 / 20.0):
        _, tr = run(p, initial_state(p, idle(egt_degR=e0)), ramp, 10.0, dt=dt)
        ends.append(t63(tr, "egt_degR", e0, e1))
    assert abs(ends[0] - ends[1]) <= 0.1


# ----------------------------------------------------------------------------- vibration
def test_healthy_vibration_is_low_and_grows_with_speed(p):
    s, tr = run(p, initial_state(p, takeoff()), lambda t: takeoff(), 5.0)
    hi = tr[-1][1]
    assert 0.2 <= hi.vibration_n1 < 1.0 and 0.2 <= hi.vibration_n2 < 1.0
    lo = indicated(p, initial_state(p, idle()))
    assert lo.vibration_n1 < 0.3 * hi.vibration_n1    # (31.9/100)^2 ~ 0.1
    assert lo.vibration_n2 < hi.vibration_n2


def test_imbalance_raises_vibration_up_to_the_cap(p):
    base = indicated(p, initial_state(p, takeoff())).vibration_n1
    s = initial_state(p, takeoff())
    _, tr = run(p, s, lambda t: takeoff(imbalance_n1=2.0), 10.0)
    assert tr[-1][1].vibration_n1 == pytest.approx(base + 2.0, rel=1e-3)
    assert tr[-1][1].vibration_n2 == pytest.approx(
        indicated(p, initial_state(p, takeoff())).vibration_n2)
    # the monitor filters: a step of imbalance is not shown at once, but within a few seconds
    assert tr[5][1].vibration_n1 < base + 0.5
    assert 0.3 <= t63(tr, "vibration_n1", base, base + 2.0) <= 3.0
    # pegged at full scale
    _, tr = run(p, s, lambda t: takeoff(imbalance_n1=20.0, imbalance_n2=9.0), 20.0)
    assert tr[-1][1].vibration_n1 == pytest.approx(5.0)
    assert tr[-1][1].vibration_n2 == pytest.approx(5.0)
    assert max(ind.vibration_n1 for _, ind, _ in tr) <= 5.0


def test_n1_vibration_reads_zero_at_low_speed(p):
    for n1, shown in ((5.0, False), (12.0, True)):
        inp = idle(n1_pct=n1, n2_pct=25.0, imbalance_n1=3.0)
        s = initial_state(p, inp)
        for ind in (indicated(p, s), step(p, s, inp, DT)[1]):
            assert (ind.vibration_n1 > 0.0) is shown
            assert ind.vibration_n2 > 0.0


# ----------------------------------------------------------------------------- alerts
def test_eng_fail_in_flight_with_fuel_on_after_its_delay(p):
    fly = idle(in_flight=True, n2_pct=75.0)
    s = initial_state(p, fly)
    s, tr = run(p, s, lambda t: fly._replace(n2_pct=40.0), 10.0)
    t = first(tr, "eng_fail")
    assert t is not None and 1.5 <= t <= 3.0       # confirmation delay ~2 s
    # hysteresis: 51 % does not clear it, 53 % does
    s, tr = run(p, s, lambda t: fly._replace(n2_pct=51.0), 5.0)
    assert tr[-1][2].eng_fail
    s2, tr = run(p, s, lambda t: fly._replace(n2_pct=53.0), 2.0)
    assert not tr[-1][2].eng_fail
    # fuel cut off clears it at once
    _, tr = run(p, s, lambda t: fly._replace(n2_pct=40.0, fuel_on=False), 1.0)
    assert not tr[0][2].eng_fail
    # never on the ground (a start, a shutdown), nor in flight with the fuel off
    for inp in (idle(n2_pct=30.0), idle(n2_pct=30.0, in_flight=True, fuel_on=False)):
        _, tr = run(p, initial_state(p, inp), lambda t: inp, 10.0, dt=0.1)
        assert first(tr, "eng_fail") is None


def test_oil_pressure_low_switch_band_and_delay(p):
    s = initial_state(p, idle())
    # 14 psid on the way down: inside the switch band, the switch stays open
    s, tr = run(p, s, lambda t: idle(oil_pressure_psid=14.0), 20.0)
    assert first(tr, "oil_pressure_low") is None
    # 11 psid: the switch closes, the alert follows after its delay
    s, tr = run(p, s, lambda t: idle(oil_pressure_psid=11.0), 20.0)
    t = first(tr, "oil_pressure_low")
    delay = p.alerts.oil_pressure_delay_s
    assert t is not None and delay <= t <= delay + 1.5
    assert 1.0 <= p.alerts.oil_pressure_delay_s <= 10.0
    # back to 14: still below the opening point, the alert holds; above 15.25 it clears
    s, tr = run(p, s, lambda t: idle(oil_pressure_psid=14.0), 10.0)
    assert tr[-1][2].oil_pressure_low
    s, tr = run(p, s, lambda t: idle(oil_pressure_psid=16.0), 10.0)
    assert not tr[-1][2].oil_pressure_low


def test_oil_pressure_low_inhibited_while_not_running(p):
    """Inhibited at fuel cutoff (shutdown, rundown, at rest) and while starting."""
    for inp in (idle(oil_pressure_psid=2.0, fuel_on=False, n2_pct=20.0),
                idle(oil_pressure_psid=0.0, fuel_on=False, n2_pct=0.0, n1_pct=0.0),
                idle(oil_pressure_psid=5.0, starting=True, n2_pct=30.0)):
        _, tr = run(p, initial_state(p, inp), lambda t: inp, 30.0, dt=0.1)
        assert first(tr, "oil_pressure_low") is None
    # a flameout in flight with the fuel still on does alert
    inp = idle(oil_pressure_psid=5.0, in_flight=True, n2_pct=25.0)
    _, tr = run(p, initial_state(p, inp), lambda t: inp, 30.0, dt=0.1)
    assert first(tr, "oil_pressure_low") is not None


def test_oil_temperature_continuous_transient_and_hysteresis(p):
    c = degC_to_degR
    inp = idle(oil_temperature_degR=c(165.0))
    s = initial_state(p, inp)
    assert not alerts(s, inp).oil_temperature     # above 160 C: allowed for 15 min
    s, tr = run(p, s, lambda t: inp, 1000.0, dt=1.0)
    t = first(tr, "oil_temperature")
    assert t is not None and 890.0 <= t <= 910.0
    # 175 C transient limit: at once
    hot = idle(oil_temperature_degR=c(176.0))
    s = initial_state(p, hot)
    assert alerts(s, hot).oil_temperature
    # hysteresis: still on at 158 C, off below 157 C
    s, tr = run(p, s, lambda t: idle(oil_temperature_degR=c(158.0)), 120.0, dt=0.5)
    assert tr[-1][2].oil_temperature
    s, tr = run(p, s, lambda t: idle(oil_temperature_degR=c(155.0)), 120.0, dt=0.5)
    assert not tr[-1][2].oil_temperature


def test_oil_filter_bypass_confirmed(p):
    s = initial_state(p, idle())
    s, tr = run(p, s, lambda t: idle(oil_filter_bypass=True), 5.0)
    t = first(tr, "oil_filter_bypass")
    assert t is not None and 1.0 <= t <= 2.0
    _, tr = run(p, s, lambda t: idle(), 1.0)
    assert not tr[0][2].oil_filter_bypass
    # a flicker shorter than the confirmation is not shown
    s = initial_state(p, idle())
    _, tr = run(p, s, lambda t: idle(oil_filter_bypass=(t % 2.0) < 0.5), 10.0)
    assert first(tr, "oil_filter_bypass") is None


def test_reverser_unlocked_and_deployed(p):
    cases = {(True, False): (False, False), (False, False): (True, False),
             (False, True): (False, True)}
    for (locked, deployed), want in cases.items():
        inp = idle(reverser_locked=locked, reverser_deployed=deployed)
        s = initial_state(p, inp)
        _, _, al = step(p, s, inp, DT)
        assert (al.reverser_unlocked, al.reverser_deployed) == want
        assert (alerts(s, inp).reverser_unlocked, alerts(s, inp).reverser_deployed) == want


def test_starter_cutout_only_past_the_margin_and_delay(p):
    cut = p.alerts.starter_cutout_pct + p.alerts.starter_cutout_margin_pct
    # a normal start: the valve open up to cut-out and a little past it while it closes
    s = initial_state(p, idle(start_valve_open=True, starting=True, n2_pct=30.0))
    _, tr = run(p, s, lambda t: idle(start_valve_open=True, starting=True,
                                     n2_pct=min(30.0 + 2.0 * t, cut - 1.0)), 30.0)
    assert first(tr, "starter_cutout") is None
    # past the margin: after the delay only
    s = initial_state(p, idle(start_valve_open=True, n2_pct=cut + 5.0))
    assert not alerts(s, idle()).starter_cutout
    s, tr = run(p, s, lambda t: idle(start_valve_open=True, n2_pct=cut + 5.0), 5.0)
    t = first(tr, "starter_cutout")
    assert t is not None and p.alerts.starter_cutout_delay_s - 0.05 <= t \
        <= p.alerts.starter_cutout_delay_s + 0.05
    # the valve closes: clear
    _, tr = run(p, s, lambda t: idle(n2_pct=cut + 5.0), 0.5)
    assert not tr[0][2].starter_cutout


def test_egt_exceedance_latched_and_maximum_remembered(p):
    c = degC_to_degR
    s = initial_state(p, takeoff())
    s, tr = run(p, s, lambda t: takeoff(egt_degR=c(990.0)), 10.0)
    assert tr[-1][2].egt_exceedance
    peak = tr[-1][1].egt_max_degR
    assert peak == pytest.approx(c(990.0), abs=0.5)
    s, tr = run(p, s, lambda t: idle(), 60.0, dt=0.5)
    assert tr[-1][2].egt_exceedance                       # latched
    assert tr[-1][1].egt_max_degR == pytest.approx(peak)  # remembered
    assert tr[-1][1].egt_degR < c(400.0)
    # a new state resets both
    s = initial_state(p, idle())
    assert not alerts(s, idle()).egt_exceedance
    assert indicated(p, s).egt_max_degR == pytest.approx(idle().egt_degR)


def test_start_egt_limit_applies_only_while_starting(p):
    c = degC_to_degR
    for starting, want in ((True, True), (False, False)):
        s = initial_state(p, idle(starting=starting, n2_pct=40.0, egt_degR=c(700.0)))
        _, tr = run(p, s, lambda t: idle(starting=starting, n2_pct=40.0, egt_degR=c(800.0)),
                    20.0, dt=0.1)
        assert tr[-1][2].egt_exceedance is want
    # below the start limit while starting: none
    s = initial_state(p, idle(starting=True, egt_degR=c(600.0)))
    _, tr = run(p, s, lambda t: idle(starting=True, egt_degR=c(740.0)), 20.0, dt=0.1)
    assert not tr[-1][2].egt_exceedance


def test_autostart_fault_passes_through(p):
    s = initial_state(p, idle())
    for fault in (True, False):
        assert step(p, s, idle(autostart_fault=fault), DT)[2].autostart_fault is fault


def test_alert_timers_do_not_depend_on_the_step_size(p):
    times = []
    for dt in (1.0 / 120.0, 1.0 / 20.0):
        s = initial_state(p, idle())
        _, tr = run(p, s, lambda t: idle(oil_filter_bypass=True, oil_pressure_psid=8.0), 10.0,
                    dt=dt)
        times.append((first(tr, "oil_filter_bypass"), first(tr, "oil_pressure_low")))
    for a, b in zip(*times):
        assert abs(a - b) <= 1.0 / 20.0 + 1e-9


# ----------------------------------------------------------------------------- data
@pytest.mark.parametrize("engine", ["cf6-class", "gexx"])
def test_limits_agree_with_the_engine_data(engine):
    """The start EGT limit and starter cut-out are the ones the engine's low-speed data uses."""
    p = load_indications(ENGINES / engine)
    low = tomllib.loads((ENGINES / engine / "lowspeed.toml").read_text())
    assert p.alerts.start_egt_limit_degR == pytest.approx(
        degC_to_degR(low["limits"]["start_egt_limit_degC"]), abs=0.01)
    assert p.alerts.starter_cutout_pct == low["starter"]["cutout_pct"]


def test_gexx_idle_and_maximum(p):
    g = load_indications(ENGINES / "gexx")
    assert 0.5 <= egt_tau_s(g, 37.2) <= 3.0 and 0.2 <= egt_tau_s(g, 91.4) <= 1.0
    for n, egt_c, p3 in ((70.0, 388.0, 37.2), (100.0, 516.0, 91.4)):
        inp = idle(n1_pct=n, n2_pct=n, egt_degR=degC_to_degR(egt_c), p3_psia=p3,
                   fuel_flow_pph=590.0, in_flight=True)
        s, tr = run(g, initial_state(g, inp), lambda t: inp, 30.0, dt=0.5)
        assert tr[-1][2] == NO_ALERT and tr[-1][1].vibration_n1 < 1.0


def _bad(tmp_path, section, key, value):
    folder = tmp_path / "eng"
    folder.mkdir()
    text = (ENGINES / "cf6-class" / "indications.toml").read_text()
    lines = []
    current = None
    for line in text.splitlines():
        if line.startswith("["):
            current = line.strip("[] ")
        if current == section and line.split("=")[0].strip() == key:
            if value is None:
                continue
            line = f"{key} = {value}"
        lines.append(line)
    if value is not None and not any(line.startswith(f"{key} =") for line in lines):
        lines.insert(lines.index(f"[{section}]") + 1, f"{key} = {value}")
    (folder / "indications.toml").write_text("\n".join(lines) + "\n")
    return folder


@pytest.mark.parametrize("section, key, value, match", [
    ("sensors", "fuel_flow_tau_s", None, "sensors.fuel_flow_tau_s': missing"),
    ("egt_probe", "flow_exponent", "1.5", "egt_probe.flow_exponent'.*outside"),
    ("egt_probe", "tau_max_s", "0.3", "egt_probe.tau_max_s'.*below tau_ref_s"),
    ("vibration", "max_units", '"five"', "vibration.max_units'.*expected a number"),
    ("vibration", "residual_n3", "0.2", "vibration.residual_n3'.*unknown key"),
    ("alerts", "oil_switch_open_psid", "12.0", "alerts.oil_switch_open_psid'.*hysteresis"),
    ("alerts", "eng_fail_clear_n2_pct", "45.0", "alerts.eng_fail_clear_n2_pct'"),
    ("alerts", "oil_temp_transient_degR", "700.0", "alerts.oil_temp_transient_degR'"),
])
def test_bad_data_names_the_key(tmp_path, section, key, value, match):
    folder = _bad(tmp_path, section, key, value)
    with pytest.raises(ConfigError, match=match) as exc:
        load_indications(folder)
    assert "indications.toml" in str(exc.value)


def test_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="indications.toml: file not found"):
        load_indications(tmp_path)


# ----------------------------------------------------------------------------- issue 14
def test_start_valve_stuck_open_shows_starter_cutout_then_the_starter_fails(p):
    """start-valve-stuck-open: the valve stays open past cut-out; STARTER CUTOUT shows after its
    delay above cut-out + margin; after [overspeed] time_s at a normal start's air above the
    overspeed N2 the starter fails (latched, no torque). A normal start never fails it."""
    from plugin.systems.start_air import ValveInputs, initial_valve, load_start_air, step_valve
    sa = load_start_air(ENGINES / "cf6-class")
    pamb, tamb, duct = 14.696, 518.67, sa.starter.ref_psig
    cut = p.alerts.starter_cutout_pct
    margin = cut + p.alerts.starter_cutout_margin_pct
    assert sa.overspeed.n2_pct == margin and 20.0 <= sa.overspeed.time_s <= 40.0

    def start(stuck, t_end=90.0, dt=0.05):
        """N2 from 20 % at 1 %/s to idle 58 % (past the margin at 35 s); with the valve stuck
        open, 0.2 %/s more from 38 s (its air spins the engine a little faster); the valve
        commanded below cut-out only."""
        v = initial_valve(sa, running=False, t_degR=tamb)
        s = initial_state(p, idle(n2_pct=20.0, starting=True, start_valve_open=True))
        t, trace = 0.0, []
        while t < t_end - 1e-9:
            t += dt
            n2 = min(20.0 + t, 58.0) + (max(0.0, t - 38.0) * 0.2 if stuck else 0.0)
            v, vo = step_valve(sa, v, ValveInputs(n2 < cut, duct, pamb, n2, tamb,
                                                  stuck_open=stuck), dt)
            s, _, al = step(p, s, idle(n2_pct=n2, start_valve_open=vo.valve_open_norm > 0.5,
                                       starting=n2 < 58.0), dt)
            trace.append((t, n2, vo, al))
        return trace
    ok = start(False)
    assert not any(vo.starter_failed or al.starter_cutout for _, _, vo, al in ok)
    assert ok[-1][2].valve_open_norm == 0.0
    tr = start(True)
    assert all(vo.valve_open_norm == 1.0 for t, _, vo, _ in tr if t > 2.0)   # never closes
    t_over = next(t for t, n2, _, _ in tr if n2 > margin)
    t_alert = next(t for t, _, _, al in tr if al.starter_cutout)
    assert t_alert == pytest.approx(t_over + p.alerts.starter_cutout_delay_s, abs=0.11)
    t_fail = next(t for t, _, vo, _ in tr if vo.starter_failed)
    assert t_fail == pytest.approx(t_over + sa.overspeed.time_s, abs=0.11)
    assert t_alert < t_fail                            # the crew sees the alert first
    after = [(vo, al) for t, _, vo, al in tr if t >= t_fail]
    assert all(vo.starter_failed and vo.torque_factor == 0.0 and vo.supply_psia == pamb
               and al.starter_cutout for vo, al in after)   # latched: no torque, alert stays
