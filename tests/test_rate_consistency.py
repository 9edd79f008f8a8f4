"""Update-rate consistency (AIR4548B 3.5.2): the Table A2 transient at engine steps of 0.005 to
0.04 s stays close to the 0.02 s trajectory."""

from __future__ import annotations

import numpy as np
import pytest

from plugin.interfaces import engine_inputs, with_lever

SLS = engine_inputs(100.0, 14.696, 518.67, 14.696)


def trajectory(model, dt):
    s, o = model.initial_state(SLS)
    n = int(round(20.0 / dt))
    t, rows = [0.0], [(o.n_rpm, o.p3_psia, o.w2_lbm_s)]
    for k in range(1, n + 1):
        t_start = (k - 1) * dt
        pla = 70.0 if 1.0 - dt / 2 <= t_start < 10.0 - dt / 2 else 100.0
        s, o = model.step(s, with_lever(SLS, pla), dt)
        t.append(k * dt)
        rows.append((o.n_rpm, o.p3_psia, o.w2_lbm_s))
    return np.array(t), np.array(rows)


@pytest.fixture(scope="module")
def reference(gexx):
    return trajectory(gexx, 0.02)


@pytest.mark.parametrize("dt", [0.005, 0.01, 0.04])
def test_trajectory_matches_the_native_rate(gexx, reference, dt):
    t_ref, y_ref = reference
    t, y = trajectory(gexx, dt)
    # common times: multiples of 0.04 s; compare where both have a sample
    for tc in np.arange(0.0, 20.0 + 1e-9, 0.04):
        i = int(round(tc / 0.02))
        j = int(round(tc / dt))
        err = np.abs(y[j] - y_ref[i]) / np.abs(y_ref[i])
        assert np.all(err < 0.01), (dt, tc, err)
    # steady states: end of each lever phase
    for tc in (1.0, 10.0, 20.0):
        i, j = int(round(tc / 0.02)), int(round(tc / dt))
        err = np.abs(y[j] - y_ref[i]) / np.abs(y_ref[i])
        assert np.all(err < 0.002), (dt, tc, err)
