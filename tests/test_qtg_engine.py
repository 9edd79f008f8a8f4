"""The QTG report's engine tests (plugin/qtg/envelope.py, consistency.py, grid.py) in quick mode,
in process: every Result well formed (its reference kind, a verdict only where the kind gives
one, a record results.json can hold, plots with unit-carrying axes, a reference band and a
measured trace); the airspeed conversion, the envelope and the windmill relation against their
sources; Part 60 Ti/Tt from plugin.metrics."""

from __future__ import annotations

import json
import math

import pytest

from plugin.metrics import response_times
from plugin.qtg import KINDS, Context, Result
from plugin.qtg import catalogue, consistency, envelope, grid

MODULES = (envelope, consistency, grid)


@pytest.fixture(scope="module")
def results() -> dict[str, Result]:
    ctx = Context(quick=True)
    out = {}
    for mod in MODULES:
        for test in mod.TESTS:
            for r in test.run(ctx):
                assert r.id.startswith(test.id), (test.id, r.id)
                assert r.id not in out
                out[r.id] = r
    return out


def test_the_modules_are_in_the_catalogue():
    ids = {t.id for t in catalogue.tests()}
    for mod in MODULES:
        assert mod.__name__.rsplit(".", 1)[1] in catalogue.MODULES
        assert {t.id for t in mod.TESTS} <= ids


def test_every_test_gives_its_results(results):
    expected = {f"{p}-{m}" for p in ("windmill-relight-envelope", "windmill-speed", "turbofan-grid",
                                     "slam-sls", "update-rate-consistency")
                for m in ("aerothermo", "tf")}
    expected |= {"tf-vs-aerothermo-steady", "tf-vs-aerothermo-slams", "tf-vs-aerothermo-subidle",
                 "model-switch"}
    assert set(results) == expected


def test_results_are_well_formed(results):
    for r in results.values():
        assert r.kind in KINDS and r.kind not in ("peer", "none")
        assert r.passed is None or type(r.passed) is bool, r.id
        rec = json.loads(json.dumps(r.record(), allow_nan=False))
        assert rec["id"] == r.id and rec["measured"] and rec["reference"] and rec["source"]
        assert r.plots, r.id
        for p in r.plots:
            for label in (p.x_label, p.y_label):
                assert " " in label and label.split()[-1], (r.id, label)   # "<quantity> <unit>"
            assert p.series and p.bands, (r.id, p.title)
            for s in p.series:
                assert len(s.x) == len(s.y) and any(math.isfinite(v) for v in s.y), (r.id, s.name)


def test_the_svg_of_every_plot(results):
    from plugin.svg import plot_svg
    for r in results.values():
        for p in r.plots:
            svg = plot_svg(p)
            assert svg.startswith("<svg") and "http" not in svg.replace(
                'xmlns="http://www.w3.org/2000/svg"', "")


def test_quick_runs_say_what_they_judge(results):
    # quick windmills (10 s) are not steady: shown, not judged
    assert results["windmill-speed-aerothermo"].passed is None
    pts = results["windmill-relight-envelope-aerothermo"].measured["points"]
    assert len(pts) == 4 and {p["inside_envelope"] for p in pts} == {True, False}
    assert all(p["windmill_phase"] == "windmill" for p in pts)
    m = results["update-rate-consistency-tf"].measured["240 Hz"]
    assert m["max_thrust_dev_pct_of_rated"] > 0.0          # a rate that differs from 120 Hz
    g = results["turbofan-grid-aerothermo"].measured
    assert g["sls_takeoff_thrust_lbf"] == pytest.approx(58000.0, rel=0.01)
    assert "sls_takeoff_bpr" not in results["turbofan-grid-tf"].measured   # TF: no BPR


def test_calibrated_airspeed_conversion():
    """NASA RP-1046 relations: at sea level KCAS = KTAS (M = V/a0); at 35,000 ft 250 KCAS is
    about M0.74 (ISA); the inverse returns the speed."""
    assert envelope.kcas_to_mach(250.0, 0.0) == pytest.approx(250.0 / 661.4788, rel=1e-4)
    assert envelope.kcas_to_mach(250.0, 35000.0) == pytest.approx(0.741, abs=0.005)
    for alt, kcas in ((5000.0, 150.0), (20000.0, 280.0), (35000.0, 350.0)):
        assert envelope.mach_to_kcas(envelope.kcas_to_mach(kcas, alt), alt) == \
            pytest.approx(kcas, rel=1e-9)


def test_envelope_and_windmill_relation_as_published():
    assert not envelope.inside_envelope(19000.0, 260.0)
    assert envelope.inside_envelope(19000.0, 270.0)
    assert not envelope.inside_envelope(20000.0, 270.0)
    assert envelope.inside_envelope(35000.0, 290.0)
    # plausibility.md's examples: about 23 % at M0.5 / 10,000 ft and 31 % at M0.8 / 35,000 ft
    from plugin.atmosphere import flight_condition
    for alt, mach, n in ((10000.0, 0.5, 23.0), (35000.0, 0.8, 31.0)):
        theta2 = flight_condition(alt, mach).t2_degR / 518.67
        assert envelope.referred_windmill_pct(mach) * math.sqrt(theta2) == \
            pytest.approx(n, abs=0.5)


def test_response_times_first_sample_and_interpolated():
    pts = [(1.0, 0.0), (1.5, 0.05), (2.0, 0.25), (2.5, 0.85), (3.0, 0.95), (4.0, 1.0)]
    assert response_times(1.0, pts, 1) == (1.0, 2.0)
    ti, tt = response_times(1.0, pts, 1, interpolate=True)
    assert ti == pytest.approx(0.5 + 0.5 * (0.1 - 0.05) / 0.2)
    assert tt == pytest.approx(1.5 + 0.5 * (0.9 - 0.85) / 0.1)
    down = [(t, 1.0 - y) for t, y in pts]                    # a deceleration
    assert response_times(1.0, down, 1, interpolate=True) == pytest.approx((ti, tt))
    assert response_times(1.0, [(1.0, 2.0), (2.0, 2.0)], 1) is None


def test_grid_slam_times_on_a_known_trace():
    """A thrust ramp idle (0) -> rated over 3.5 s from the lever at 1 s, sampled at 0.1 s, cut
    at once at 15 s: 10 % at 1.35 s, 90 % at 4.15 s, 95 % at 4.325 s: the first samples past
    them 0.4, 3.2 and 3.4 s after the lever."""
    rows = []
    for k in range(301):
        t = k / 10
        f = 0.0 if t >= grid.SLAM_DOWN_S else min(max(t - 1.0, 0.0) / 3.5, 1.0) * grid.RATED_LBF
        rows.append((t, f, 20.0 + f / 1000.0))
    tm = grid.slam_times(rows)
    assert tm["t95_thrust_s"] == pytest.approx(3.4)
    assert (tm["accel_ti_thrust_s"], tm["accel_tt_thrust_s"]) == pytest.approx((0.4, 3.2))
    assert (tm["accel_ti_n1_s"], tm["accel_tt_n1_s"]) == pytest.approx((0.4, 3.2))
    assert (tm["decel_ti_thrust_s"], tm["decel_tt_thrust_s"]) == pytest.approx((0.0, 0.0))
    assert tm["idle_thrust_pct_of_rated"] == 0.0
