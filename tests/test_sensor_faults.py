"""Sensor failure modes in the cockpit indications (issue 14; plugin/systems/indications.py,
[sensor_faults] of indications.toml): each MAVLink FAILURE_TYPE mode on its sensor after the
normal lag, the healthy chain kept underneath so that clearing restores it, what the alerts read,
deterministic noise, and the neutral path (NO_SENSOR_FAULTS) unchanged. Pure functions."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from plugin.interfaces import NO_SENSOR_FAULTS, SensorFaults
from plugin.systems.indications import (Alerts, IndicationInputs, alert_text, alerts, indicated,
                                        initial_state, load_indications, step)
from plugin.units import degC_to_degR

ENGINES = Path(__file__).resolve().parent.parent / "engines"
DT = 0.05                      # the data bus's period (indications.toml [sensors] update_period_s)
BITS = {name: 1 << i for i, name in enumerate(SensorFaults._fields)}


@pytest.fixture(scope="module")
def p():
    return load_indications(ENGINES / "cf6-class")


def cruise(**kw) -> IndicationInputs:
    """cf6-class near take-off power in flight, healthy."""
    base = dict(n1_pct=100.0, n2_pct=100.0, egt_degR=degC_to_degR(800.0), fuel_flow_pph=19500.0,
                p3_psia=439.0, oil_pressure_psid=80.0, oil_temperature_degR=degC_to_degR(110.0),
                oil_quantity_qt=19.0, oil_filter_bypass=False, reverser_locked=True,
                reverser_deployed=False, start_valve_open=False, in_flight=True, fuel_on=True,
                starting=False, autostart_fault=False)
    base.update(kw)
    return IndicationInputs(**base)


def fly(p, inp_of_t, t_end, s=None, t0=0.0, dt=DT):
    """Steps from t0 to t_end with inputs inp_of_t(t) (t_s = t at the step's end); the last
    state and the list of (t, Indicated, Alerts)."""
    s = initial_state(p, inp_of_t(t0)) if s is None else s
    out = []
    for i in range(1, round((t_end - t0) / dt) + 1):
        t = t0 + i * dt
        s, ind, al = step(p, s, inp_of_t(t)._replace(t_s=t), dt)
        out.append((t, ind, al))
    return s, out


def slam(t: float) -> float:
    """True EGT: 800 C falling to 550 C over the first second (a chop)."""
    return degC_to_degR(800.0 - 250.0 * min(max(t, 0.0), 1.0))


def faulted(**modes) -> SensorFaults:
    return SensorFaults(**modes)


# ------------------------------------------------------------------ the neutral path
def test_no_fault_is_the_healthy_path(p):
    inp = cruise(egt_degR=slam(0.0))
    s1, tr1 = fly(p, lambda t: cruise(egt_degR=slam(t)), 5.0)
    s2, tr2 = fly(p, lambda t: cruise(egt_degR=slam(t), sensor_faults=SensorFaults()), 5.0)
    assert tr1 == tr2 and s1 == s2 and s1.faults is None      # equal modes all 0: no memory
    assert all(ind.invalid_mask == 0 for _, ind, _ in tr1)
    assert initial_state(p, inp).faults is None


# ------------------------------------------------------------------ each mode
def test_off_reads_the_zero_signal_and_sets_its_invalid_bit(p):
    lo_egt = p.faults.egt_range_degR[0]
    for name, field, zero in (("n1", "n1_pct", 0.0), ("egt", "egt_degR", lo_egt),
                              ("fuel_flow", "fuel_flow_pph", 0.0),
                              ("vibration", "vibration_n2", 0.0)):
        _, tr = fly(p, lambda t: cruise(sensor_faults=faulted(**{name: 1})), 1.0)
        ind = tr[-1][1]
        assert getattr(ind, field) == zero
        assert ind.invalid_mask == BITS[name]
    assert degC_to_degR(-60.0) == pytest.approx(lo_egt)        # the ICD's range, not 0 degR
    _, tr = fly(p, lambda t: cruise(sensor_faults=faulted(n1=1, oil_quantity=1)), 1.0)
    assert tr[-1][1].invalid_mask == BITS["n1"] | BITS["oil_quantity"] == 1 | 64


def test_an_invalid_reading_raises_no_alert(p):
    """N2 off in flight is not an engine failure, EGT off not an exceedance; the EICAS does not
    evaluate a parameter it flags invalid."""
    _, tr = fly(p, lambda t: cruise(sensor_faults=faulted(n2=1, egt=1, oil_temperature=1)), 10.0)
    assert tr[-1][1].n2_pct == 0.0 and tr[-1][2] == Alerts(*([False] * len(Alerts._fields)))


def test_stuck_egt_holds_while_the_truth_moves_by_more_than_50_C(p):
    """Issue 14 acceptance (sensor-egt mode 2): the indicated EGT holds in a slam."""
    s0, _ = fly(p, lambda t: cruise(), 2.0)
    held = indicated(p, s0).egt_degR
    s, tr = fly(p, lambda t: cruise(egt_degR=slam(t - 2.0), sensor_faults=faulted(egt=2)), 8.0,
                s=s0, t0=2.0)
    assert slam(0.0) - slam(6.0) > 50.0 * 1.8
    assert all(ind.egt_degR == held for _, ind, _ in tr)
    assert s.egt_degR == pytest.approx(slam(6.0), abs=1.0)     # the healthy chain ran on
    # cleared: the healthy reading at once, as if the sensor had never failed
    _, tr_ok = fly(p, lambda t: cruise(egt_degR=slam(t - 2.0)), 8.0, s=s0, t0=2.0)
    _, ind, _ = step(p, s, cruise(egt_degR=slam(6.0), t_s=8.0), 0.0)
    assert ind == tr_ok[-1][1]


def test_garbage_is_deterministic_inside_the_range_and_differs_by_engine(p):
    def trace(seed):
        _, tr = fly(p, lambda t: cruise(sensor_faults=faulted(n1=3, oil_pressure=3),
                                        noise_seed=seed), 5.0)
        return [(ind.n1_pct, ind.oil_pressure_psid) for _, ind, _ in tr]
    a, b, c = trace(0), trace(0), trace(1)
    assert a == b                                              # the same inputs, the same trace
    assert a != c                                              # another engine's noise
    lo, hi = p.faults.n1_range_pct
    n1s = [x for x, _ in a]
    assert all(lo <= x <= hi for x in n1s)
    assert len(set(n1s)) == len(n1s)                           # a new value at every sample
    assert max(n1s) - min(n1s) > 0.5 * (hi - lo)               # spread over the range
    assert [x for x, _ in a] != [y for _, y in a]              # channels draw apart


def test_wrong_reads_its_fraction_of_the_signal(p):
    _, tr = fly(p, lambda t: cruise(sensor_faults=faulted(n1=4, egt=4)), 1.0)
    ind = tr[-1][1]
    f = p.faults.wrong_factor
    assert f == 0.85
    assert ind.n1_pct == pytest.approx(f * 100.0)              # 15 % low: the EEC overspeeds
    lo = p.faults.egt_range_degR[0]
    assert ind.egt_degR == pytest.approx(lo + f * (slam(0.0) - lo))
    assert ind.invalid_mask == 0


def test_slow_takes_its_time_constant_times_the_factor(p):
    """Fuel flow's 2 s lag x 10: 63 % of a step in 20 s instead of 2 s."""
    ff1 = 25000.0
    s0 = initial_state(p, cruise())
    _, tr = fly(p, lambda t: cruise(fuel_flow_pph=ff1, sensor_faults=faulted(fuel_flow=5)), 40.0,
                s=s0)
    target = 19500.0 + 0.632 * (ff1 - 19500.0)
    t63 = next(t for t, ind, _ in tr if ind.fuel_flow_pph >= target)
    assert t63 == pytest.approx(p.faults.slow_factor * p.sensors.fuel_flow_tau_s, abs=0.1)


def test_delayed_lags_by_the_delay(p):
    """N1 steps 100 -> 90 % at t = 1 s: the delayed reading is the healthy one 2 s late."""
    n1 = lambda t: 100.0 if t < 1.0 - 1e-9 else 90.0
    s0 = initial_state(p, cruise())
    _, healthy = fly(p, lambda t: cruise(n1_pct=n1(t)), 6.0, s=s0)
    _, late = fly(p, lambda t: cruise(n1_pct=n1(t), sensor_faults=faulted(n1=6)), 6.0, s=s0)
    lag = round(p.faults.delay_s / DT)
    assert lag == p.delay_slots == 40
    assert [ind.n1_pct for _, ind, _ in late[lag:]] == \
        [ind.n1_pct for _, ind, _ in healthy[:-lag]]
    assert all(ind.n1_pct == 100.0 for _, ind, _ in late[:lag])


def test_intermittent_toggles_off_and_good(p):
    _, tr = fly(p, lambda t: cruise(sensor_faults=faulted(n2=7)), 60.0)
    off = [ind.invalid_mask == BITS["n2"] for _, ind, _ in tr]
    assert off[0]                                              # it starts off
    toggles = sum(a != b for a, b in zip(off, off[1:]))
    mean = p.faults.intermittent_mean_s
    assert 0.5 * 60.0 / mean <= toggles <= 1.5 * 60.0 / mean   # about one per mean interval
    for (_, ind, _), o in zip(tr, off):
        assert ind.n2_pct == (0.0 if o else pytest.approx(100.0))
    _, again = fly(p, lambda t: cruise(sensor_faults=faulted(n2=7)), 60.0)
    assert again == tr                                         # deterministic


def test_clearing_any_mode_restores_the_healthy_reading(p):
    """Mode 0 after any mode: the reading the healthy chain gives (it ran underneath)."""
    inp_of = lambda t, m: cruise(egt_degR=slam(t), fuel_flow_pph=19500.0 - 3000.0 * min(t, 1.0),
                                 sensor_faults=faulted(egt=m, fuel_flow=m))
    _, ok = fly(p, lambda t: inp_of(t, 0), 6.0)
    for mode in range(1, 8):
        s, _ = fly(p, lambda t: inp_of(t, mode), 3.0)
        _, tr = fly(p, lambda t: inp_of(t, 0), 6.0, s=s, t0=3.0)
        assert tr[0][1][:9] == ok[round(3.0 / DT)][1][:9], mode
        assert tr[0][1].invalid_mask == 0
        assert tr[-1][1][:9] == ok[-1][1][:9]


def test_a_step_of_zero_keeps_the_failed_readings(p):
    for mode in range(1, 8):
        s, tr = fly(p, lambda t: cruise(egt_degR=slam(t), sensor_faults=faulted(egt=mode)), 2.0)
        inp = cruise(egt_degR=slam(2.0), sensor_faults=faulted(egt=mode), t_s=2.0)
        s2, ind, _ = step(p, s, inp, 0.0)
        assert ind == tr[-1][1] == indicated(p, s2), mode


# ------------------------------------------------------------------ what the alerts read
def test_alerts_read_the_failed_reading(p):
    """Oil temperature stuck hot keeps its alert while the truth cools; EGT garbage over the
    redline latches the exceedance."""
    hot = degC_to_degR(180.0)
    s0, _ = fly(p, lambda t: cruise(oil_temperature_degR=hot), 60.0)
    assert alerts(s0, cruise()).oil_temperature
    _, tr = fly(p, lambda t: cruise(sensor_faults=faulted(oil_temperature=2)), 120.0, s=s0,
                t0=60.0)
    assert all(al.oil_temperature for _, _, al in tr)
    _, tr = fly(p, lambda t: cruise(), 120.0, s=s0, t0=60.0)
    assert not tr[-1][2].oil_temperature                       # healthy: it clears
    _, tr = fly(p, lambda t: cruise(sensor_faults=faulted(egt=3)), 5.0)
    assert tr[-1][2].egt_exceedance


def test_the_low_oil_pressure_switch_reads_the_healthy_pressure(p):
    """The switch is not the transmitter: a failed transmitter neither raises nor hides it."""
    _, tr = fly(p, lambda t: cruise(sensor_faults=faulted(oil_pressure=1)), 10.0)
    assert tr[-1][1].oil_pressure_psid == 0.0 and not tr[-1][2].oil_pressure_low
    s0, _ = fly(p, lambda t: cruise(sensor_faults=faulted(oil_pressure=2)), 1.0)
    _, tr = fly(p, lambda t: cruise(oil_pressure_psid=5.0, sensor_faults=faulted(oil_pressure=2)),
                11.0, s=s0, t0=1.0)
    assert tr[-1][1].oil_pressure_psid == pytest.approx(80.0) and tr[-1][2].oil_pressure_low


def test_eng_fail_reads_a_wrong_n2(p):
    """A wrong (low) N2 below sustainable idle in flight: ENG FAIL (the EICAS is fooled)."""
    _, tr = fly(p, lambda t: cruise(n2_pct=55.0, sensor_faults=faulted(n2=4)), 5.0)
    assert tr[-1][1].n2_pct == pytest.approx(0.85 * 55.0) and tr[-1][2].eng_fail


def test_no_nan_reaches_the_records(p):
    for mode in range(8):
        sf = SensorFaults(*([mode] * len(SensorFaults._fields)))
        s, tr = fly(p, lambda t: cruise(egt_degR=slam(t), sensor_faults=sf), 5.0)
        for _, ind, _ in tr:
            assert all(math.isfinite(x) for x in ind)
        assert all(math.isfinite(x) for x in s[:22] if not isinstance(x, bool))


# ------------------------------------------------------------------ the new alerts
def test_fire_loop_fault_and_chip_pass_through_with_their_texts(p):
    inp = cruise(fire_warning=True, fire_loop_fault=True, chip=True)
    _, _, al = step(p, initial_state(p, cruise()), inp, DT)
    assert al.fire and al.fire_loop_fault and al.oil_chip
    assert al[:9] == (False,) * 9                             # the old ones, in their order
    assert Alerts._fields[-3:] == ("fire", "fire_loop_fault", "oil_chip")
    assert alert_text("fire") == "FIRE ENG"
    assert alert_text("fire_loop_fault") == "FIRE LOOP FAULT"
    assert alert_text("oil_chip") == "OIL CHIP DETECTED"
    assert alert_text("oil_pressure_low") == "OIL PRESSURE LOW"   # the rest unchanged


def test_neutral_default_is_the_shared_record():
    assert IndicationInputs._field_defaults["sensor_faults"] is NO_SENSOR_FAULTS
