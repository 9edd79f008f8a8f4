"""A TF engine given a malfunction that acts on the model is moved to its aerothermo model in
the same frame; a fault that hands the engine down at once (a flameout, a seizing spool) must
then start the low-speed regime from the TF model's last outputs, which are not the aerothermo
model's (found flying the instructor station: INJECT_FAILURE OFF on a TF engine)."""

import pytest

from plugin.interfaces import AircraftSide, Ambient, Controls
from plugin.malfunctions import insert
from plugin.propulsion import Propulsion


@pytest.mark.parametrize("mid", ["flameout", "n2-seizure"])
def test_a_running_tf_engine_takes_a_model_fault_that_hands_it_down(mid):
    p = Propulsion(["cf6-class"], feed_tanks=None, model="tf", report=lambda *a: None)
    amb = Ambient(10.11, 483.0, 0.45, 480.0)         # about 10,000 ft, M0.45
    side = AircraftSide(on_ground=False)
    c = [Controls(0.7)]
    p.start(amb, c, [True], side=side)
    dt, t = 1 / 120, 0.0
    for _ in range(60):
        p.step(t, dt, amb, c, side=side)
        t += dt
    n2_before = p.outs[0].n2_pct
    p.submit(insert(0, mid, 1.0))
    for _ in range(int(10.0 / dt)):
        p.step(t, dt, amb, c, side=side)
        t += dt
    o = p.outs[0]
    assert any("switched to its aerothermo model" in e for _, e in p.events)
    assert not o.lit
    assert o.n2_pct < n2_before - 10.0
