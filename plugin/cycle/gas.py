"""Gas properties: cubic enthalpy/temperature fits for air and combustion products (GEXX)."""

from __future__ import annotations

from dataclasses import dataclass

from ..config import Section, load, num, nums
from ..tables import fct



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

    @staticmethod
    def from_section(s: Section) -> "GasModel":
        return load(GasModel, s)

    # the cubics are written out (not cubic()) because they sit on the step's hot path
    def h_air(self, t_degR: float) -> float:
        c = self.air_h_from_t
        return ((c[3] * t_degR + c[2]) * t_degR + c[1]) * t_degR + c[0]

    def t_air(self, h_btu_lbm: float) -> float:
        c = self.air_t_from_h
        return ((c[3] * h_btu_lbm + c[2]) * h_btu_lbm + c[1]) * h_btu_lbm + c[0]

    def h_products(self, t_degR: float, far: float) -> float:
        """Enthalpy of products at fuel-air ratio far (lines 1523-1525)."""
        c = self.products_hj_from_t
        return (1.0 + self.shift_gain * (t_degR + self.shift_offset_degR) * far) \
            * (((c[3] * t_degR + c[2]) * t_degR + c[1]) * t_degR + c[0])

    def t_products(self, h_btu_lbm: float, far: float, c: tuple[float, ...]) -> float:
        """Temperature of products from enthalpy, with the station's copy of the fit c."""
        hj = (1.0 - self.strip_gain * (h_btu_lbm + self.strip_offset) * far) * h_btu_lbm
        return ((c[3] * hj + c[2]) * hj + c[1]) * hj + c[0]

    def gamma_of_h(self, h_btu_lbm: float) -> float:
        return fct(h_btu_lbm, self.gamma_h0, self.gamma_dh, self.gamma)
