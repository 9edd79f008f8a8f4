"""The malfunction catalogue and bus (plugin/malfunctions.py): the data, the commands every source
submits, and what the bus makes of them per frame. Pure: no engine model, no JSBSim."""

from __future__ import annotations

import math

import pytest

from conftest import ROOT
from plugin.config import ConfigError
from plugin.interfaces import NEW, NO_EFFECTS
from plugin.malfunctions import (MODEL_ENTRIES, SENSOR_OF, Bus, FrameContext, clear, clear_all,
                                 insert, load_bus, load_catalogue, load_magnitudes)

ISSUE_IDS = (
    "fan-damage hpc-deterioration hpt-deterioration lpt-deterioration compressor-stall "
    "severe-damage n1-seizure n2-seizure flameout rollback fuel-flow-fluctuation "
    "fuel-pump-failure fuel-leak hot-start hung-start no-light-off starter-failure "
    "start-valve-stuck-open tailpipe-fire oil-leak oil-pump-failure oil-filter-clog "
    "bearing-failure reverser-fails-to-deploy reverser-fails-to-stow "
    "reverser-uncommanded-deploy engine-fire fire-loop-fault eec-alternate-mode "
    "vsv-off-schedule bleed-valve-stuck sensor-n1 sensor-n2 sensor-egt sensor-fuel-flow "
    "sensor-oil-pressure sensor-oil-temperature sensor-oil-quantity sensor-vibration").split()
RUNNING = FrameContext(90.0, 98.0, True, "run", 15000.0, 1.0, 60.0)


def bus(types=("cf6-class",) * 4, seed=0) -> Bus:
    return load_bus(list(types), {t: ROOT / "engines" / t for t in set(types)}, seed)


def frames(b: Bus, t0: float, t1: float, dt: float = 0.05, ctx=RUNNING):
    t = t0
    out = None
    while t < t1 - 1e-9:
        out = b.update(t, dt, [ctx] * b.n)
        t += dt
    return out


def test_the_catalogue_has_every_entry_the_issue_names_once():
    cat = load_catalogue()
    ids = [e.id for e in cat.entries]
    assert len(ids) == len(set(ids))
    assert set(ISSUE_IDS) <= set(ids)
    assert [e.index for e in cat.entries] == list(range(len(ids)))
    for e in cat.entries:
        assert e.acts_on and e.indications and e.listed_by
        assert (e.kind == "sensor") == (e.id in SENSOR_OF)
    assert set(MODEL_ENTRIES) <= set(ids)


def test_every_entry_is_available_on_cf6_class_and_gexx_has_what_it_has_parts_for():
    cat = load_catalogue()
    cf6 = load_magnitudes(ROOT / "engines" / "cf6-class", cat)
    assert {e.id for e in cat.entries} <= set(cf6)
    gexx = load_magnitudes(ROOT / "engines" / "gexx", cat)
    for absent in ("fan-damage", "lpt-deterioration", "n1-seizure", "reverser-fails-to-deploy",
                   "eec-alternate-mode", "vsv-off-schedule", "bleed-valve-stuck"):
        assert absent not in gexx
    assert {"hpc-deterioration", "n2-seizure", "flameout", "oil-leak", "sensor-egt"} <= set(gexx)


def test_magnitudes_refuse_unknown_keys_and_entries(tmp_path):
    cat = load_catalogue()
    (tmp_path / "malfunctions.toml").write_text("[hpc-deterioration]\nhpc_efff = -0.03\n")
    with pytest.raises(ConfigError, match="hpc-deterioration.hpc_efff.*unknown key"):
        load_magnitudes(tmp_path, cat)
    (tmp_path / "malfunctions.toml").write_text("[no-such-thing]\n")
    with pytest.raises(ConfigError, match="not in the catalogue"):
        load_magnitudes(tmp_path, cat)
    (tmp_path / "malfunctions.toml").write_text("[rollback]\nmin_pph = 700.0\n")
    with pytest.raises(ConfigError, match="rollback.drift_s.*missing"):
        load_magnitudes(tmp_path, cat)


@pytest.mark.parametrize("cmd, why", [
    (insert(0, "no-such-malfunction"), "not in the catalogue"),
    (insert(0, "hpc-deterioration", 1.5), "outside 0..1"),
    (insert(0, "sensor-egt", 9), "not one of"),
    (insert(0, "sensor-egt", 2.5), "not one of"),
    (insert(0, "fire-loop-fault", 3), "loops"),
    (insert(7, "flameout"), "engines 0..3"),
    (insert(0, "flameout", math.nan), "not a number"),
    (insert(0, "flameout", 1.0, onset_s=-1.0), "onset delay"),
])
def test_bad_commands_are_refused_with_the_reason(cmd, why):
    with pytest.raises(ValueError, match=why):
        bus().submit(cmd)


def test_an_entry_the_engine_lacks_is_refused():
    b = bus(("gexx",))
    with pytest.raises(ValueError, match="not available on engine 0"):
        b.submit(insert(0, "reverser-uncommanded-deploy"))


def test_insert_onset_ramp_and_clear():
    b = bus()
    b.submit(insert(1, "hpc-deterioration", 1.0, onset_s=2.0, ramp_s=4.0))
    e = frames(b, 0.0, 1.0)
    assert e[1] is NO_EFFECTS                       # before its onset
    e = frames(b, 1.0, 4.0)                          # 2 s into its 4 s ramp
    assert e[1].health.hpc_eff == pytest.approx(1 - 0.03 * 0.5, abs=0.002)
    e = frames(b, 4.0, 7.0)
    assert e[1].health.hpc_eff == pytest.approx(0.97)
    assert e[0] is NO_EFFECTS and e[2] is NO_EFFECTS
    assert b.masks[1] == 1 << b.cat.entry("hpc-deterioration").index
    b.submit(clear(1, "hpc-deterioration"))
    e = frames(b, 7.0, 7.1)
    assert e[1] is NO_EFFECTS and b.masks[1] == 0
    texts = [t for _, t in b.events]
    assert any("inserted: severity 1, onset in 2 s, ramp 4 s" in t for t in texts)
    assert any("active" in t for t in texts) and any("cleared" in t for t in texts)


def test_all_engines_and_clear_all():
    b = bus()
    b.submit(insert(-1, "oil-filter-clog", 0.5))
    b.submit(insert(2, "sensor-n2", 3))
    e = frames(b, 0.0, 0.2)
    assert all(x.systems.oil_filter_clog == pytest.approx(0.485) for x in e)
    assert e[2].systems.sensors.n2 == 3 and e[1].systems.sensors.n2 == 0
    b.submit(clear_all(2))
    e = frames(b, 0.2, 0.3)
    assert e[2] is NO_EFFECTS and e[1].systems.oil_filter_clog > 0


def test_noise_is_seeded_the_same_flight_gives_the_same_trace():
    def trace(seed):
        b = bus(seed=seed)
        b.submit(insert(0, "fuel-flow-fluctuation", 1.0))
        out = []
        for k in range(100):
            out.append(b.update(0.05 * k, 0.05, [RUNNING] * 4)[0].faults.fuel_scale)
        return out
    a, b_, c = trace(1), trace(1), trace(2)
    assert a == b_ and a != c
    assert max(a) - min(a) > 0.05 and all(0.85 < x < 1.15 for x in a)


def test_a_stall_below_half_recovers_by_itself_and_a_locked_one_needs_idle():
    b = bus()
    b.submit(insert(0, "compressor-stall", 0.3))
    e = frames(b, 0.0, 1.0)
    assert e[0].health.hpc_flow < 0.85 and e[0].systems.imbalance_n2 > 0
    frames(b, 1.0, 5.0)
    assert "compressor-stall" not in b.active[0]
    assert any("recovered by itself" in t for _, t in b.events)
    b.submit(insert(0, "compressor-stall", 0.8))
    frames(b, 5.0, 30.0)
    assert "compressor-stall" in b.active[0]            # the lever still at take-off
    idle = RUNNING._replace(throttle_norm=0.0)
    frames(b, 30.0, 31.0, ctx=idle)
    assert "compressor-stall" in b.active[0]            # not 2 s at idle yet
    frames(b, 31.0, 32.5, ctx=idle)
    assert "compressor-stall" not in b.active[0]


def test_bearing_distress_progresses_only_while_the_engine_runs():
    b = bus()
    b.submit(insert(0, "bearing-failure", 1.0))
    e = frames(b, 0.0, 10.0, dt=0.5)
    assert e[0].systems.chip and e[0].systems.imbalance_n2 == 0.0
    off = RUNNING._replace(lit=False, n2_pct=0.0, n1_pct=0.0)
    e = frames(b, 10.0, 400.0, dt=0.5, ctx=off)        # shut down: it stops where it is
    assert e[0].faults.hp_drag_lbf_ft == 0.0 and e[0].systems.bearing_heat_btu_s == 0.0
    e = frames(b, 400.0, 600.0, dt=0.5)
    assert e[0].systems.imbalance_n2 > 2.0 and e[0].faults.hp_drag_lbf_ft > 0.0
    stages = [t for _, t in b.events if "bearing-failure:" in t]
    assert len(stages) == 4


def test_oil_starvation_inserts_bearing_distress():
    b = bus()
    b.submit(insert(0, "oil-leak", 1.0))
    starved = RUNNING._replace(oil_pressure_psid=3.0)
    frames(b, 0.0, 59.0, dt=0.5, ctx=starved)
    assert "bearing-failure" not in b.active[0]
    frames(b, 59.0, 61.0, dt=0.5, ctx=starved)
    assert "bearing-failure" in b.active[0]
    assert b.active[0]["bearing-failure"].source == "oil starvation"


def test_surge_margin_used_up_on_an_acceleration_starts_a_stall():
    b = bus()
    b.submit(insert(0, "vsv-off-schedule", 1.0))
    steady = RUNNING._replace(n2_pct=70.0)
    frames(b, 0.0, 2.0, ctx=steady)
    assert "compressor-stall" not in b.active[0]       # steady: margin left
    t, n2 = 2.0, 70.0
    while t < 4.0:                                      # 10 %/s acceleration
        n2 += 0.5
        b.update(t, 0.05, [steady._replace(n2_pct=n2)] * 4)
        t += 0.05
    assert "compressor-stall" in b.active[0]
    assert b.active[0]["compressor-stall"].source == "surge margin"


def test_effects_on_the_model_are_flagged_for_the_tf_engines():
    b = bus()
    b.submit(insert(0, "sensor-oil-pressure", 2))
    b.submit(insert(1, "flameout"))
    e = frames(b, 0.0, 0.1)
    assert not e[0].acts_on_model and e[0].health is NEW
    assert e[1].acts_on_model and e[1].faults.blowout


def test_settled_effects_are_kept_and_processes_recomputed():
    b = bus()
    b.submit(insert(0, "hpc-deterioration", 1.0, ramp_s=0.2))
    b.submit(insert(1, "fuel-flow-fluctuation", 1.0))
    e1 = list(frames(b, 0.0, 0.5))               # (update returns its own list, refilled)
    e2 = list(frames(b, 0.5, 1.0))
    assert e2[0] is e1[0]                          # settled: the same record, no work
    assert e2[1].faults.fuel_scale != e1[1].faults.fuel_scale     # noise: every frame
    b.submit(insert(0, "hpc-deterioration", 0.5))  # a command unsettles it
    e3 = frames(b, 1.0, 1.1)
    assert e3[0].health.hpc_eff == pytest.approx(1 - 0.015)
