"""Gas properties: cubic enthalpy/temperature fits for air and combustion products (GEXX)."""

from __future__ import annotations

from dataclasses import dataclass

from ..config import Section
from ..tables import fct



@dataclass(frozen=True, slots=True)
class GasModel:
    air_h_from_t: tuple[float, ...]
    air_t_from_h: tuple[float, ...]
    products_hj_from_t: tuple[float, ...]
    shift_gain: float
    shift_offset_degR: float
    strip_gain: float
    strip_offset: float
    t_from_hj_turbine_inlet: tuple[float, ...]
    t_from_hj_turbine_exit: tuple[float, ...]
    t_from_hj_nozzle: tuple[float, ...]
    gamma_h0: float
    gamma_dh: float
    gamma: tuple[float, ...]

    @staticmethod
    def from_section(s: Section) -> "GasModel":
        g = GasModel(
            air_h_from_t=s.take_floats("air_h_from_t", 4),
            air_t_from_h=s.take_floats("air_t_from_h", 4),
            products_hj_from_t=s.take_floats("products_hj_from_t", 4),
            shift_gain=s.take_float("products_shift_gain", 0.0, 0.01),
            shift_offset_degR=s.take_float("products_shift_offset_degR", 0.0, 1e4),
            strip_gain=s.take_float("products_strip_gain", 0.0, 0.01),
            strip_offset=s.take_float("products_strip_offset", 0.0, 1e4),
            t_from_hj_turbine_inlet=s.take_floats("products_t_from_hj_turbine_inlet", 4),
            t_from_hj_turbine_exit=s.take_floats("products_t_from_hj_turbine_exit", 4),
            t_from_hj_nozzle=s.take_floats("products_t_from_hj_nozzle", 4),
            gamma_h0=s.take_float("gamma_h0"),
            gamma_dh=s.take_float("gamma_dh", 1e-6),
            gamma=s.take_floats("gamma", min_len=2, lo=1.0, hi=1.7),
        )
        s.finish()
        return g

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
