"""Component health (interfaces.Health) moves the physics at the map calls, and the engine control
reads its sensors (interfaces.Sensed): signs and rough magnitudes against what deterioration and a
biased sensor do to a real engine; the neutral records change nothing."""

from __future__ import annotations

import pytest

from plugin.atmosphere import flight_condition
from plugin.engines import load_engine
from plugin.interfaces import NEW, TRUE_SENSORS, Health, Sensed, engine_inputs, with_command

FAN_LEVER = 0.6            # part power: the EEC's N1 loop governs, no limiter active
GEXX_PLA = 100.0


@pytest.fixture(scope="module")
def fan():
    return load_engine("cf6-class").running_model


@pytest.fixture(scope="module")
def jet():
    return load_engine("gexx").running_model


def sls(model, lever, health=NEW, **kw):
    fc = flight_condition(0.0, 0.0, 0.0, model.p.inlet_recovery)
    return engine_inputs(lever, fc.p2_psia, fc.t2_degR, fc.pamb_psia, health=health, **kw)


def steady(model, lever, health=NEW):
    return model.initial_state(sls(model, lever, health))[1]


# ------------------------------------------------------------------------------ turbofan
def test_hpc_efficiency_loss_raises_egt_and_fuel_at_the_same_n1(fan):
    """3 % HPC efficiency: the EEC holds N1; the core needs more work per unit pressure rise,
    so more fuel and a hotter turbine (fingerprints: some 5-10 K EGT per point of HPC
    efficiency, about 1 % fuel)."""
    new, worn = steady(fan, FAN_LEVER), steady(fan, FAN_LEVER, Health(hpc_eff=0.97))
    assert worn.n1_pct == pytest.approx(new.n1_pct, abs=1e-4)
    assert 10.0 < worn.egt_degR - new.egt_degR < 60.0          # degR: 6 to 33 K
    assert 0.01 < worn.wf_pph / new.wf_pph - 1.0 < 0.06


def test_turbine_flow_capacity_shifts_the_spool_match(fan):
    """The HP/LP work split follows the ratio of the turbines' flow capacities: a smaller LPT
    (or a larger HPT) raises the HPT exit pressure, the HPT does less work and N2 falls at the
    same N1; the other way round it rises."""
    new = steady(fan, FAN_LEVER)
    dn2 = {k: steady(fan, FAN_LEVER, Health(**{k: v})).n2_pct / new.n2_pct - 1.0
           for k, v in (("lpt_flow", 0.97), ("hpt_flow", 0.97))}
    assert dn2["lpt_flow"] < -0.004            # about -0.8 %
    assert dn2["hpt_flow"] > 0.0015            # about +0.3 %
    up = steady(fan, FAN_LEVER, Health(lpt_flow=1.03)).n2_pct / new.n2_pct - 1.0
    assert up > 0.004
    assert steady(fan, FAN_LEVER, Health(lpt_flow=0.97)).n1_pct == pytest.approx(new.n1_pct,
                                                                                abs=1e-4)


def test_burner_efficiency_loss_costs_its_share_of_fuel(fan):
    """2 % combustion efficiency: about 2 % more fuel for the same N1, the cycle otherwise the
    same (the same heat is released)."""
    new, worn = steady(fan, FAN_LEVER), steady(fan, FAN_LEVER, Health(burner_eff=0.98))
    assert worn.wf_pph / new.wf_pph - 1.0 == pytest.approx(1.0 / 0.98 - 1.0, rel=0.1)
    assert worn.n2_pct == pytest.approx(new.n2_pct, rel=1e-3)
    assert worn.egt_degR == pytest.approx(new.egt_degR, abs=3.0)


# ------------------------------------------------------------------------------ GEXX
def test_gexx_compressor_efficiency_loss_raises_egt_at_the_same_speed(jet):
    """The GEXX control holds corrected speed (PLA) and P3/P2 (A8): a less efficient compressor
    needs more work for the same pressure ratio, so more fuel and a hotter exhaust."""
    new, worn = steady(jet, GEXX_PLA), steady(jet, GEXX_PLA, Health(hpc_eff=0.97))
    assert worn.n_pct == pytest.approx(new.n_pct, abs=1e-4)
    assert worn.p3q2 == pytest.approx(new.p3q2, rel=1e-5)
    assert 5.0 < worn.egt_degR - new.egt_degR < 60.0
    assert worn.wf_pph > new.wf_pph


def test_gexx_burner_and_nozzle_health(jet):
    """Burner efficiency costs fuel at the same speed; a smaller nozzle throat is opened by the
    A8 loop by as much (the effective area is what the cycle sees)."""
    new = steady(jet, GEXX_PLA)
    burner = steady(jet, GEXX_PLA, Health(burner_eff=0.98))
    assert burner.wf_pph / new.wf_pph - 1.0 == pytest.approx(1.0 / 0.98 - 1.0, rel=0.15)
    nozzle = steady(jet, GEXX_PLA, Health(core_nozzle_area=0.97))
    assert nozzle.a8_in2 * 0.97 == pytest.approx(new.a8_in2, rel=1e-4)
    assert nozzle.thrust_lbf == pytest.approx(new.thrust_lbf, rel=1e-4)


# ------------------------------------------------------------------------------ below idle
def ground_start(eng, health, dt=0.05, until=90.0, fuel_at=10.0):
    """Starter and ignition from rest, fuel at fuel_at: (N2 at 25 s, time to idle or None,
    peak EGT)."""
    inp = sls(eng, eng.lever_range[0], health, starter=True, ignition=True, cutoff=True)
    s, o = eng.initial_state(inp, running=False)
    n2_25 = t_run = None
    peak = 0.0
    for k in range(int(round(until / dt))):
        t = k * dt
        if abs(t - fuel_at) < dt / 2:
            inp = with_command(inp, cutoff=False)
        s, o = eng.step(s, inp, dt)
        peak = max(peak, o.egt_degR)
        if abs(t - 25.0) < dt / 2:
            n2_25 = o.n2_pct
        if t_run is None and o.phase == "run":
            t_run = t
    return n2_25, t_run, peak


def test_a_worn_compressor_starts_slower_and_hotter():
    """5 % HPC efficiency on the low-speed gas path: the start accelerates slower (less surplus
    torque), and the GEXX reaches idle later with a hotter start; the new engine starts as
    before."""
    for name in ("gexx", "cf6-class"):
        eng = load_engine(name)
        n2_new, t_new, pk_new = ground_start(eng, NEW)
        n2_worn, t_worn, pk_worn = ground_start(eng, Health(hpc_eff=0.95))
        assert t_new is not None, name
        assert n2_worn < n2_new - 0.5, name                  # % N2 at 25 s
        assert t_worn is None or t_worn > t_new + 3.0, name  # slower to idle (or hung short)
        if name == "gexx":
            assert pk_worn > pk_new + 5.0                    # degR


def test_windmill_speed_falls_with_turbine_efficiency():
    """A dead cf6-class at 35,000 ft M0.80: the ram drives the rotors through the turbines; a
    less efficient HPT windmills the core slower."""
    eng = load_engine("cf6-class")
    fc = flight_condition(35000.0, 0.8, 0.0, eng.p.inlet_recovery)

    def windmill(health):
        inp = engine_inputs(0.0, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach,
                            health=health)
        s, o = eng.initial_state(inp)
        inp = with_command(inp, cutoff=True)
        for _ in range(int(100.0 / 0.05)):
            s, o = eng.step(s, inp, 0.05)
        return o
    new, worn = windmill(NEW), windmill(Health(hpt_eff=0.95))
    assert new.phase == worn.phase == "windmill"
    assert worn.n2_pct < new.n2_pct - 0.5


# ------------------------------------------------------------------------------ sensors
@pytest.mark.parametrize("model", ["aerothermo", "tf"])
def test_a_low_reading_n1_sensor_makes_the_engine_overspeed_by_as_much(model):
    """The N1 sensor reads 3 % low: the EEC governs the reading to the demand, so the true N1
    settles about 3 % above the governed value (1 / 0.97)."""
    eng = load_engine("cf6-class", model=model)
    inp = sls(eng, 0.5)
    s, o = eng.initial_state(inp)
    n1_governed = o.n1_pct
    dt = 1.0 / 60.0
    for _ in range(int(30.0 / dt)):
        s, o = eng.step(s, inp._replace(sensed=Sensed(n1_pct=0.97 * o.n1_pct)), dt)
    assert o.n1_pct / n1_governed == pytest.approx(1.0 / 0.97, rel=2e-3)


def test_gexx_control_reads_its_speed_sensor(jet):
    """A GEXX speed reading 2 % low: the control holds the reading at the PLA demand, the true
    speed runs about 2 % higher."""
    inp = sls(jet, 90.0)
    s, o = jet.initial_state(inp)
    n_governed = o.n_pct
    for _ in range(int(20.0 / jet.p.native_dt_s)):
        s, o = jet.step(s, inp._replace(sensed=Sensed(n1_pct=0.98 * o.n_pct)), jet.p.native_dt_s)
    assert o.n_pct / n_governed == pytest.approx(1.0 / 0.98, rel=3e-3)


# ------------------------------------------------------------------------------ neutral
@pytest.mark.parametrize("name,model,lever", [("cf6-class", "aerothermo", 0.3),
                                              ("cf6-class", "tf", 0.3),
                                              ("gexx", "aerothermo", 80.0)])
def test_neutral_health_and_sensors_change_nothing(name, model, lever):
    """Fresh Health() and Sensed() records (not the module's singletons) give exactly the default
    results: steady state and a slam, bit for bit."""
    eng = load_engine(name, model=model)
    hi = eng.lever_range[1]
    runs = []
    for health, sensed in ((NEW, TRUE_SENSORS), (Health(), Sensed())):
        inp = sls(eng, lever, health)._replace(sensed=sensed)
        s, o = eng.initial_state(inp)
        trace = [o.thrust_lbf, o.fuel_flow_pph, o.egt_degR]
        slam = inp._replace(command=inp.command._replace(lever=hi))
        for _ in range(120):
            s, o = eng.step(s, slam, 1.0 / 60.0)
            trace += [o.thrust_lbf, o.n1_pct, o.n2_pct, o.fuel_flow_pph, o.egt_degR]
        runs.append(trace)
    assert runs[0] == runs[1]
