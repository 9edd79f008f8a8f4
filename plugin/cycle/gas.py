"""Gas properties: cubic enthalpy/temperature fits for air and combustion products (GEXX)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..config import Section, load, num, nums
from ..jit import kernel

# the packed form the kernels read (pack_gas): the fits, then the gamma table
G_AIR_H, G_AIR_T, G_PROD_H = 0, 4, 8                 # cubic coefficients
G_SHIFT_GAIN, G_SHIFT_OFF, G_STRIP_GAIN, G_STRIP_OFF = 12, 13, 14, 15
G_T_INLET, G_T_EXIT, G_T_NOZZLE = 16, 20, 24          # products T(hj) at each station
G_GAMMA_H0, G_GAMMA_DH, G_GAMMA_N, G_GAMMA = 28, 29, 30, 31
STATION_INLET, STATION_EXIT, STATION_NOZZLE = G_T_INLET, G_T_EXIT, G_T_NOZZLE


@kernel
def h_air(g, t_degR):
    return ((g[G_AIR_H + 3] * t_degR + g[G_AIR_H + 2]) * t_degR + g[G_AIR_H + 1]) * t_degR \
        + g[G_AIR_H]


@kernel
def t_air(g, h_btu_lbm):
    return ((g[G_AIR_T + 3] * h_btu_lbm + g[G_AIR_T + 2]) * h_btu_lbm + g[G_AIR_T + 1]) \
        * h_btu_lbm + g[G_AIR_T]


@kernel
def h_products(g, t_degR, far):
    """Enthalpy of products at fuel-air ratio far (lines 1523-1525)."""
    return (1.0 + g[G_SHIFT_GAIN] * (t_degR + g[G_SHIFT_OFF]) * far) \
        * (((g[G_PROD_H + 3] * t_degR + g[G_PROD_H + 2]) * t_degR + g[G_PROD_H + 1]) * t_degR
           + g[G_PROD_H])


@kernel
def t_products(g, h_btu_lbm, far, station):
    """Temperature of products from enthalpy, with the station's copy of the fit (station:
    STATION_INLET, STATION_EXIT or STATION_NOZZLE)."""
    hj = (1.0 - g[G_STRIP_GAIN] * (h_btu_lbm + g[G_STRIP_OFF]) * far) * h_btu_lbm
    c = station
    return ((g[c + 3] * hj + g[c + 2]) * hj + g[c + 1]) * hj + g[c]


@kernel
def gamma_of_h(g, h_btu_lbm):
    """Ratio of specific heats on enthalpy: the equally spaced table, clamped (GEXX FCT)."""
    x0 = g[G_GAMMA_H0]
    n = int(g[G_GAMMA_N])
    if h_btu_lbm > x0:
        pos = (h_btu_lbm - x0) / g[G_GAMMA_DH]
        if pos + 1.0 < n:
            i = int(pos)
            return g[G_GAMMA + i] + (pos - i) * (g[G_GAMMA + i + 1] - g[G_GAMMA + i])
        return g[G_GAMMA + n - 1]
    return g[G_GAMMA]


def pack_gas(m) -> np.ndarray:
    return np.array(m.air_h_from_t + m.air_t_from_h + m.products_hj_from_t
                    + (m.shift_gain, m.shift_offset_degR, m.strip_gain, m.strip_offset)
                    + m.t_from_hj_turbine_inlet + m.t_from_hj_turbine_exit + m.t_from_hj_nozzle
                    + (m.gamma_h0, m.gamma_dh, float(len(m.gamma))) + m.gamma, dtype=np.float64)



@dataclass(frozen=True, slots=True)
class GasModel:
    air_h_from_t: tuple[float, ...] = nums(4)
    air_t_from_h: tuple[float, ...] = nums(4)
    products_hj_from_t: tuple[float, ...] = nums(4)
    shift_gain: float = num(0.0, 0.01, key="products_shift_gain")
    shift_offset_degR: float = num(0.0, 1e4, key="products_shift_offset_degR")
    strip_gain: float = num(0.0, 0.01, key="products_strip_gain")
    strip_offset: float = num(0.0, 1e4, key="products_strip_offset")
    t_from_hj_turbine_inlet: tuple[float, ...] = nums(4, key="products_t_from_hj_turbine_inlet")
    t_from_hj_turbine_exit: tuple[float, ...] = nums(4, key="products_t_from_hj_turbine_exit")
    t_from_hj_nozzle: tuple[float, ...] = nums(4, key="products_t_from_hj_nozzle")
    gamma_h0: float = num()
    gamma_dh: float = num(1e-6)
    gamma: tuple[float, ...] = nums(min_len=2, lo=1.0, hi=1.7)
    packed: np.ndarray = field(default=None, compare=False, repr=False)   # derived: pack_gas

    def __post_init__(self) -> None:
        object.__setattr__(self, "packed", pack_gas(self))

    @staticmethod
    def from_section(s: Section) -> "GasModel":
        return load(GasModel, s)

    # the interpreter's callers (initialization, the low-speed gas path) read the same kernels
    def h_air(self, t_degR: float) -> float:
        return h_air(self.packed, t_degR)

    def t_air(self, h_btu_lbm: float) -> float:
        return t_air(self.packed, h_btu_lbm)

    def h_products(self, t_degR: float, far: float) -> float:
        return h_products(self.packed, t_degR, far)

    def t_products(self, h_btu_lbm: float, far: float, station: int) -> float:
        """Temperature of products from enthalpy, with the station's copy of the fit."""
        return t_products(self.packed, h_btu_lbm, far, station)

    def gamma_of_h(self, h_btu_lbm: float) -> float:
        return gamma_of_h(self.packed, h_btu_lbm)
