"""Standard atmosphere and engine-face conditions against published ISA values."""

from __future__ import annotations

import pytest

from plugin.atmosphere import flight_condition, isa, ram_recovery_mil_e_5008b


@pytest.mark.parametrize("alt,p,t", [(0.0, 14.696, 518.67), (10000.0, 10.108, 483.03),
                                     (35000.0, 3.458, 393.85), (36089.24, 3.2825, 389.97),
                                     (50000.0, 1.6825, 389.97), (80000.0, 0.4004, 397.86)])
def test_isa_table(alt, p, t):
    pa, ta = isa(alt)
    assert pa == pytest.approx(p, rel=1e-3)
    assert ta == pytest.approx(t, abs=0.05)


def test_isa_deviation_changes_temperature_only():
    p0, t0 = isa(20000.0)
    p1, t1 = isa(20000.0, 27.0)
    assert p1 == p0 and t1 == pytest.approx(t0 + 27.0)


def test_ram_conditions():
    fc = flight_condition(35000.0, 0.8)
    assert fc.t2_degR == pytest.approx(393.85 * 1.128, rel=1e-4)
    assert fc.p2_psia == pytest.approx(3.458 * 1.128 ** 3.5, rel=1e-3)
    assert fc.v0_ft_s == pytest.approx(0.8 * 972.9, rel=2e-3)     # speed of sound 972.9 ft/s
    assert ram_recovery_mil_e_5008b(0.9) == 1.0
    assert ram_recovery_mil_e_5008b(2.0) == pytest.approx(0.925)


def test_outside_the_atmosphere_is_an_error():
    with pytest.raises(ValueError, match="outside the standard atmosphere"):
        isa(150000.0)
