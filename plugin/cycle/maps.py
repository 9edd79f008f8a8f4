"""Generic component maps rescaled to a design point, as cycle codes scale maps.

A map is read at its own design point (its "map design point") and four scalars carry it to the
component's design point: pressure ratio (on PR - 1), corrected flow, efficiency and corrected speed.
Off design the map is read at the scaled coordinates and its outputs scaled back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..jit import kernel
from . import compressor as cm
from . import turbine as tm
from .compressor import CompressorMap
from .turbine import TurbineMap


@kernel
def compressor_evaluate(c, gh, n_rel_pct, vsv_offset_deg, rni):
    """ScaledCompressor.evaluate on the packed scaled map c: pressure ratio, corrected flow,
    efficiency."""
    vsv = cm.vsv_nominal_deg(c, n_rel_pct) + vsv_offset_deg
    _, wrb, _, ti, ta = cm.map_evaluate(c, gh, n_rel_pct, vsv, rni, 1.0, 1.0)
    return (1.0 + ti * c[cm.C_S_TAU]) ** 3.5, wrb * c[cm.C_S_FLOW], ti / ta * c[cm.C_S_EFF]


@kernel
def turbine_evaluate(c, pr, n_rpm, t_degR, hl_guess, idx, bisect):
    """ScaledTurbine.evaluate on the packed scaled map c: flow function, efficiency, the new
    loss, indices and off_map."""
    t_map = t_degR * c[tm.T_S_TEMP]
    xn_map = n_rpm * c[tm.T_S_SPEED] * math.sqrt(c[tm.T_S_TEMP])
    # the scalar acts on the ideal temperature-drop ratio (gamma 4/3), keeping the map's loading
    # coefficient, as the compressor's acts on the ideal temperature-rise ratio
    pr_map = (1.0 - (1.0 - pr ** -0.25) * c[tm.T_S_PR]) ** -4.0
    if bisect:
        idx = tm.map_initial_indices(c, pr_map, xn_map, t_map, hl_guess)
    wrb, hrm, hl_new, _, idx, off_map, h_ideal = tm.map_evaluate(c, pr_map, xn_map, t_map,
                                                                 hl_guess, idx)
    eff = hrm / h_ideal * c[tm.T_S_EFF] if h_ideal > 0.0 else 0.0
    return wrb * c[tm.T_S_FLOW], eff, hl_new, idx, off_map


@dataclass(frozen=True, slots=True)
class ScaledCompressor:
    """A CMP2X map scaled to a compressor design point.

    Speed is given as n_rel_pct = 100 * (N / N_design) * sqrt(T_in_design / T_in): the map's own
    design speed is PNRM 100. Outputs are pressure ratio, corrected flow W*sqrt(theta)/delta at the
    component inlet (lbm/s) and adiabatic efficiency.

    The pressure-ratio scalar acts on the ideal temperature-rise ratio (PR^(1/3.5) - 1), not on
    PR - 1: that keeps the map's work coefficient (rise over blade speed squared) against flow, so
    a low-ratio fan scaled from a 6:1 core map still has its pressure rise growing as speed squared.
    """
    cmap: CompressorMap
    gh_design: float
    s_tau: float
    s_flow: float
    s_eff: float
    packed: np.ndarray = field(default=None, compare=False, repr=False)   # derived

    def __post_init__(self) -> None:
        a = self.cmap.packed.copy()
        a[[cm.C_GH_DESIGN, cm.C_S_TAU, cm.C_S_FLOW, cm.C_S_EFF]] = (self.gh_design, self.s_tau,
                                                                   self.s_flow, self.s_eff)
        object.__setattr__(self, "packed", a)

    @staticmethod
    def design(cmap: CompressorMap, gh_design: float, pr: float, wc_lbm_s: float, eff: float,
               rni: float) -> "ScaledCompressor":
        _, wrb, _, ti, ta = cmap.evaluate(gh_design, 100.0, cmap.nominal_vsv_deg(100.0), rni,
                                          1.0, 1.0)
        return ScaledCompressor(cmap, gh_design, (pr ** (1.0 / 3.5) - 1.0) / ti, wc_lbm_s / wrb,
                                eff / (ti / ta))

    def evaluate(self, gh: float, n_rel_pct: float, vsv_offset_deg: float,
                 rni: float) -> tuple[float, float, float]:
        """vsv_offset_deg: stator angle off the map's nominal schedule (0 on schedule)."""
        return compressor_evaluate(self.packed, float(gh), float(n_rel_pct),
                                   float(vsv_offset_deg), float(rni))


@dataclass(frozen=True, slots=True)
class ScaledTurbine:
    """A TRB41X map scaled to a turbine design point.

    Inputs: pressure ratio, speed (rpm), inlet temperature, the loss guess (a use-before-calculated
    quantity in map units, carried by the engine) and the curve indices. Outputs: flow function
    W*sqrt(T)/P at the inlet, adiabatic efficiency, the recomputed loss, new indices, off_map.
    """
    tmap: TurbineMap
    s_pr: float          # map / component ideal temperature-drop ratio, 1 - PR^(-1/4)
    s_speed: float       # map N/sqrt(T) per component N/sqrt(T)
    s_temp: float        # map T per component T (the map's ideal-work temperature correction)
    s_flow: float
    s_eff: float
    packed: np.ndarray = field(default=None, compare=False, repr=False)   # derived

    def __post_init__(self) -> None:
        a = self.tmap.packed.copy()
        a[[tm.T_S_PR, tm.T_S_SPEED, tm.T_S_TEMP, tm.T_S_FLOW, tm.T_S_EFF]] = (
            self.s_pr, self.s_speed, self.s_temp, self.s_flow, self.s_eff)
        object.__setattr__(self, "packed", a)

    @staticmethod
    def map_point(tmap: TurbineMap, pr: float, xnr: float, t_degR: float):
        """Flow, efficiency, converged loss and indices of the map at one point."""
        xn = xnr * t_degR ** 0.5
        hl = 0.0
        idx = tmap.initial_indices(pr, xn, t_degR, hl)
        for _ in range(200):
            wrb, hrm, hl_new, _, idx, _, h_ideal = tmap.evaluate(pr, xn, t_degR, hl, idx)
            if abs(hl_new - hl) < 1e-12:
                break
            hl = hl_new
        return wrb, hrm / h_ideal, hl, idx

    @staticmethod
    def design(tmap: TurbineMap, map_pr: float, map_xnr: float, map_t_degR: float, pr: float,
               xnr: float, t_degR: float, flow_fn: float, eff: float):
        wrb, eff_m, hl, idx = ScaledTurbine.map_point(tmap, map_pr, map_xnr, map_t_degR)
        st = ScaledTurbine(tmap, (1.0 - map_pr ** -0.25) / (1.0 - pr ** -0.25), map_xnr / xnr,
                           map_t_degR / t_degR, flow_fn / wrb, eff / eff_m)
        return st, hl, idx

    def evaluate(self, pr: float, n_rpm: float, t_degR: float, hl_guess: float, idx,
                 bisect: bool = False):
        return turbine_evaluate(self.packed, float(pr), float(n_rpm), float(t_degR),
                                float(hl_guess), tuple(idx), bisect)
