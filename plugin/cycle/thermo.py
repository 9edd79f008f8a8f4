"""Compression and expansion with the gas model's variable properties.

The isentropic exit temperature uses the ratio of specific heats of the gas table taken at the
mean enthalpy of the process (one correction pass), which follows the fall of gamma with
temperature that a fixed 1.4 or 1.33 would miss (about 8 % of HPC work at a pressure ratio of 12).
"""

from __future__ import annotations

from .gas import GasModel


def compress(gas: GasModel, t_in: float, h_in: float, pr: float,
             eff: float) -> tuple[float, float, float]:
    """Exit temperature, exit enthalpy and specific work (Btu/lbm) of air compressed by pr."""
    g = gas.gamma_of_h(h_in)
    h_is = gas.h_air(t_in * pr ** ((g - 1.0) / g))
    g = gas.gamma_of_h(0.5 * (h_in + h_is))
    dh = (gas.h_air(t_in * pr ** ((g - 1.0) / g)) - h_in) / eff
    h_out = h_in + dh
    return gas.t_air(h_out), h_out, dh


def expand_ideal(gas: GasModel, h_in: float, t_in: float, far: float, pr: float) -> float:
    """Isentropic enthalpy drop (Btu/lbm) of combustion products expanding by pr."""
    g = gas.gamma_of_h(h_in)
    h_is = gas.h_products(t_in * pr ** (-(g - 1.0) / g), far)
    g = gas.gamma_of_h(0.5 * (h_in + h_is))
    return h_in - gas.h_products(t_in * pr ** (-(g - 1.0) / g), far)
