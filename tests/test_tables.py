"""Curve lookups keep the seed's semantics (FCT, CMP2X's inline lookups, CRVX1)."""

from __future__ import annotations

import pytest

from plugin.tables import crvx1_search, crvx1_step, crvx1_value, fct, segment

YS = (10.0, 20.0, 40.0)        # at x = 5, 7, 9


def test_fct_interpolates_and_clamps():
    assert fct(6.0, 5.0, 2.0, YS) == 15.0
    assert fct(8.5, 5.0, 2.0, YS) == 35.0
    assert fct(4.0, 5.0, 2.0, YS) == 10.0      # below: first point
    assert fct(9.0, 5.0, 2.0, YS) == 40.0      # at and above the end: last point
    assert fct(99.0, 5.0, 2.0, YS) == 40.0


def test_segment_extrapolates_from_the_end_intervals():
    assert segment(145.0, 0.0, 0.1, 15) == (13, pytest.approx(1.5))
    assert segment(-5.0, 0.0, 0.1, 15) == (0, pytest.approx(-0.5))
    assert segment(37.0, 0.0, 0.1, 15) == (3, pytest.approx(0.7))


XS = (0.0, 1.0, 3.0, 4.0, 10.0)


@pytest.mark.parametrize("x,i", [(0.0, 0), (0.5, 0), (1.0, 0), (2.0, 1), (3.5, 2), (4.0, 2),
                                 (9.9, 3), (10.0, 3)])
def test_crvx1_bisection(x, i):
    assert crvx1_search(XS, x) == i


def test_crvx1_remembered_index_moves_one_interval_per_call():
    i = crvx1_search(XS, 0.5)
    assert i == 0
    i = crvx1_step(XS, 9.0, i)     # far jump: only one interval ...
    assert i == 1
    ys = (0.0, 10.0, 30.0, 40.0, 100.0)
    # ... so the value extrapolates the remembered interval, as the listing does
    assert crvx1_value(XS, ys, 9.0, i) == pytest.approx(10.0 + (9.0 - 1.0) * 10.0)
    for _ in range(3):
        i = crvx1_step(XS, 9.0, i)
    assert i == 3 and crvx1_value(XS, ys, 9.0, i) == pytest.approx(90.0)
