"""Compression and expansion with the gas model's variable properties.

The isentropic exit temperature uses the ratio of specific heats of the gas table taken at the
mean enthalpy of the process (one correction pass), which follows the fall of gamma with
temperature that a fixed 1.4 or 1.33 would miss (about 8 % of HPC work at a pressure ratio of 12).

The kernels take the packed gas model (gas.pack_gas); compress and expand_ideal are their forms
for a GasModel.
"""

from __future__ import annotations

from ..jit import kernel
from .gas import GasModel, gamma_of_h, h_air, h_products, t_air


@kernel
def compress_k(g, t_in, h_in, pr, eff):
    g0 = gamma_of_h(g, h_in)
    h_is = h_air(g, t_in * pr ** ((g0 - 1.0) / g0))
    g1 = gamma_of_h(g, 0.5 * (h_in + h_is))
    dh = (h_air(g, t_in * pr ** ((g1 - 1.0) / g1)) - h_in) / eff
    h_out = h_in + dh
    return t_air(g, h_out), h_out, dh


@kernel
def expand_ideal_k(g, h_in, t_in, far, pr):
    g0 = gamma_of_h(g, h_in)
    h_is = h_products(g, t_in * pr ** (-(g0 - 1.0) / g0), far)
    g1 = gamma_of_h(g, 0.5 * (h_in + h_is))
    return h_in - h_products(g, t_in * pr ** (-(g1 - 1.0) / g1), far)


def compress(gas: GasModel, t_in: float, h_in: float, pr: float,
             eff: float) -> tuple[float, float, float]:
    """Exit temperature, exit enthalpy and specific work (Btu/lbm) of air compressed by pr."""
    return compress_k(gas.packed, t_in, h_in, pr, eff)


def expand_ideal(gas: GasModel, h_in: float, t_in: float, far: float, pr: float) -> float:
    """Isentropic enthalpy drop (Btu/lbm) of combustion products expanding by pr."""
    return expand_ideal_k(gas.packed, h_in, t_in, far, pr)
