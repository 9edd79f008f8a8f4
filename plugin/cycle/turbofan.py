"""Two-spool separate-flow high-bypass turbofan, real-time aerothermo model.

Stations (AS755): 2 fan face; 13 fan bypass exit, 17 bypass nozzle; 21 fan hub exit, 24 booster
inlet, 25 booster exit, 26 HPC inlet, 3 HPC exit; 4 burner exit, 41 HPT rotor inlet (after the
chargeable cooling), 45 HPT exit after the LPT cooling mixes (EGT station), 48 LPT inlet, 5 LPT
exit, 7 core nozzle.

Balance structure (AIR4548B 4.3.3.5): the use-before-calculated quantities (turbine loss guesses,
burner metal temperature) lag one step, the shaft speeds are integrated explicitly, and only six
continuity balances remain: booster and HPC flow, HPT and LPT flow function, core and bypass nozzle
flow. Their independents are the fan, booster and HPC operating-line parameters, the bypass ratio and
the two turbine pressure ratios. They are solved with a fixed number of passes per step using a
Jacobian computed at initialization and updated by the damped Broyden formula (Eq. 14).

Malfunctions (the inputs' Faults): the fuel delivered is the EEC's command times fuel_scale,
capped at fuel_max_pph (the state's wf_pph is what is delivered, its ctrl_ru the EEC's own
command); the shaft drags take their power Q omega from the spools' balances (the steady solver
ignores them). Flame and regime are the full-range wrapper's (fullrange.py, phases.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ..control.fadec import TurbofanControl
from ..control.fadec import TRUE_SENSED, sensed_vector
from ..interfaces import (NEW, NO_FAULTS, TRUE_SENSORS, Capabilities, EngineInputs, Health,
                          Loads, engine_inputs, health_vector, limit)
from ..units import P_SL_PSIA, T_SL_DEGR
from .gas import GasModel
from .maps import ScaledCompressor, ScaledTurbine
from . import turbofan_kernel as K
from .solver import OFF_MAP, newton

N_BAL = K.N_BAL   # continuity balances


# a steady state of the running engine lies at or above its idle (the EEC's idle governor); below
# this fraction of the idle N2 a root of the balance is off its domain (the low-speed model's,
# which the full-range wrapper hands down to at 0.9 of idle)
STEADY_N2_MIN_FRAC_OF_IDLE = 0.8


def _inverse(jac: np.ndarray) -> np.ndarray:
    """Inverse of the balance Jacobian (the kernels' own elimination); its pseudo-inverse where a
    map is read on a clamped (flat) stretch and one independent has lost its influence."""
    jac = np.ascontiguousarray(jac, dtype=np.float64)
    out = np.empty_like(jac)
    if K.invert(jac, out) and np.all(np.isfinite(out)):
        return out
    return np.linalg.pinv(jac)


def _inputs(inp: EngineInputs) -> np.ndarray:
    """The inputs vector of the kernels (turbofan_kernel.I_*)."""
    fl, ld, fa = inp.flight, inp.loads, inp.faults
    return np.array((fl.p2_psia, fl.t2_degR, fl.pamb_psia, fl.v0_ft_s, ld.bleed_frac,
                     ld.offtake_hp, fa.lp_drag_lbf_ft, fa.hp_drag_lbf_ft), dtype=np.float64)




@dataclass(frozen=True, slots=True)
class TurbofanParams:
    name: str
    lever_default: float
    native_dt_s: float
    max_step_s: float
    gas: GasModel
    fan: ScaledCompressor
    booster: ScaledCompressor
    hpc: ScaledCompressor
    hpt: ScaledTurbine
    lpt: ScaledTurbine
    control: TurbofanControl
    fan_core_pr_ratio: float
    reynolds_p_gain: float
    reynolds_t2_gain: float
    inlet_recovery: float
    fan_hub_duct_dp: float
    booster_duct_dp: float
    burner_dp: float
    hpt_lpt_duct_dp: float
    core_exhaust_dp: float
    bypass_duct_dp: float
    hpt_cooling_frac: float
    lpt_cooling_frac: float
    bleed_max_frac: float
    offtake_max_hp: float
    fuel_lhv_btu_lbm: float
    combustion_eff: float
    soak_h_gain: float
    soak_metal_capacity_btu_degR: float
    core_thrust_coeff: float
    bypass_thrust_coeff: float
    core_area_in2: float          # effective (cd * geometric) throat areas
    bypass_area_in2: float
    lp_inertia_slug_ft2: float
    hp_inertia_slug_ft2: float
    lp_parasitic_btu_s: float     # at design speed, varying as N^2
    hp_parasitic_btu_s: float
    n1_design_rpm: float
    n2_design_rpm: float
    t21_design_degR: float
    t25_design_degR: float
    # design-point references (balance error scales, initial guesses)
    x_design: tuple[float, ...]
    w21_design: float
    w13_design: float
    ff_hpt_design: float
    ff_lpt_design: float
    w45_design: float
    hl_hpt_design: float
    hl_lpt_design: float
    idx_hpt_design: tuple[int, int, int, int, int]
    idx_lpt_design: tuple[int, int, int, int, int]
    wf_design_pph: float
    balance_passes: int
    broyden_damping: float
    refresh_residual: float
    step_limits: tuple[float, ...]          # largest change of each independent in one step
    independent_floors: tuple[float, float]  # smallest bypass ratio, turbine pressure ratio
    input_ranges: tuple[float, float, float, float, float, float]   # P2, T2, Pamb min/max
    design_summary: tuple[tuple[str, float], ...] = ()
    low_speed_maps: LowSpeedMaps | None = None   # None: the maps as scaled at every speed
    # design corrected flows W sqrt(T) / P at the inlets of the fan hub duct, booster duct,
    # burner, HPT-LPT duct, core exhaust and bypass duct: each loss dP/P is its design value
    # times (corrected flow / design)^2 (a duct's loss goes as its dynamic head); () keeps the
    # design fractions at every flow
    duct_q_design: tuple[float, ...] = ()
    packed: np.ndarray = field(default=None, compare=False, repr=False)   # derived: the kernels'

    def __post_init__(self) -> None:
        object.__setattr__(self, "packed", K.pack_turbofan(self))


class SpeedCorrection(NamedTuple):
    """Multipliers on one component's rescaled map (flow capacity, efficiency) against its
    spool's corrected speed (% of design, at the engine-face temperature): a smooth step (cubic,
    level at each knot, so the balance's Jacobian has no jump) between the knots, the first
    knot's values below it, 1 at and above the last knot (the design region, where the maps are
    as scaled). Read by the kernel turbofan_kernel.speed_correction."""
    speed_pct: tuple[float, ...]
    flow: tuple[float, ...]
    eff: tuple[float, ...]


NO_CORRECTION = SpeedCorrection((0.0,), (1.0,), (1.0,))


class LowSpeedMaps(NamedTuple):
    """Each component's low-speed map correction (engine.toml [low_speed_maps])."""
    fan: SpeedCorrection = NO_CORRECTION
    booster: SpeedCorrection = NO_CORRECTION
    hpc: SpeedCorrection = NO_CORRECTION
    hpt: SpeedCorrection = NO_CORRECTION
    lpt: SpeedCorrection = NO_CORRECTION


class TurbofanState(NamedTuple):
    """State at the end of a step. w: the balance's carried arrays in one buffer (the kernels'
    W_* layout): x, the independents carried to the next step (already corrected by the last
    pass's Newton step), jac and jinv, the carried Jacobian and its inverse (the properties
    x, jac, jinv are views of it; make one with balance_buffer)."""
    n1_rpm: float
    n2_rpm: float
    n1dot_rpm_s: float
    n2dot_rpm_s: float
    tm_burner_degR: float
    qpc_btu_s: float
    hl_hpt: float
    hl_lpt: float
    idx_hpt: tuple
    idx_lpt: tuple
    w: np.ndarray
    wf_pph: float               # fuel flow command in force
    ctrl_ru: float              # control: fuel-flow ratio units Wf/P3 (pph/psia)
    p3_psia: float              # last evaluation's measurements the control reads
    egt_degR: float
    last_out: object = None     # outputs of the last evaluation: held if a step fails
    ctrl_elapsed_s: float = 0.0 # time since the EEC last ran
    ctrl_trim: float = 0.0      # control: the N2 demand's trim (fraction of design N2)

    @property
    def x(self) -> np.ndarray:
        return self.w[K.W_X:K.W_X + N_BAL]

    @property
    def jac(self) -> np.ndarray:
        return self.w[K.W_JAC:K.W_JAC + N_BAL * N_BAL].reshape(N_BAL, N_BAL)

    @property
    def jinv(self) -> np.ndarray:
        return self.w[K.W_JINV:K.W_JINV + N_BAL * N_BAL].reshape(N_BAL, N_BAL)


def balance_buffer(x, jac, jinv) -> np.ndarray:
    """A state's w from the independents, the Jacobian and its inverse."""
    w = np.zeros(K.N_W)
    w[K.W_X:K.W_X + N_BAL] = x
    w[K.W_JAC:K.W_JAC + N_BAL * N_BAL] = np.asarray(jac, dtype=np.float64).ravel()
    w[K.W_JINV:K.W_JINV + N_BAL * N_BAL] = np.asarray(jinv, dtype=np.float64).ravel()
    return w


class TurbofanOutputs(NamedTuple):
    lever: float
    phase: str
    n1_rpm: float
    n2_rpm: float
    n1_pct: float
    n2_pct: float
    n1dot_rpm_s: float
    n2dot_rpm_s: float
    wf_pph: float
    w2_lbm_s: float
    bpr: float
    opr: float
    p3_psia: float
    t3_degR: float
    t4_degR: float
    t41_degR: float
    t45_degR: float
    t5_degR: float
    p5_psia: float
    thrust_core_lbf: float
    thrust_bypass_lbf: float
    thrust_lbf: float
    ram_drag_lbf: float
    bleed_lbm_s: float
    w_core_exit_lbm_s: float      # nozzle flows as the nozzles pass them
    w_bypass_exit_lbm_s: float
    pw_fan_btu_s: float
    pw_booster_btu_s: float
    pw_hpc_btu_s: float
    pw_hpt_btu_s: float
    pw_lpt_btu_s: float
    pw_offtake_btu_s: float
    pw_parasitic_lp_btu_s: float
    pw_parasitic_hp_btu_s: float
    fan_pr: float
    hpc_pr: float
    hpt_pr: float
    lpt_pr: float
    residual_max: float
    passes: int
    off_map: bool
    energy_error: float           # (energy in - out) / fuel heat released, see evaluate()
    starter_engaged: bool = False
    lit: bool = True

    @property
    def egt_degR(self) -> float:
        """EGT is measured at the LPT inlet (T49 practice of the CF6-80C2): T45 here."""
        return self.t45_degR

    @property
    def fuel_flow_pph(self) -> float:
        return self.wf_pph

    @property
    def w_bypass_lbm_s(self) -> float:
        """The fan stream's flow (what a thrust reverser turns)."""
        return self.w_bypass_exit_lbm_s

    @property
    def w_core_lbm_s(self) -> float:
        """The core's inlet flow (W21)."""
        return self.w2_lbm_s / (1.0 + self.bpr) if self.bpr == self.bpr else 0.0


# the outputs' numeric fields in the station vector, in TurbofanOutputs' order (n1 .. residual
# max), then off_map and the energy error
_OUT_IDX = np.array([K.V_N1, K.V_N2, K.V_N1_REL, K.V_N2_REL, K.V_N1DOT, K.V_N2DOT, K.V_WF_PPH,
                     K.V_W2, K.V_BPR, K.V_OPR, K.V_P3, K.V_T3, K.V_T4, K.V_T41, K.V_T45, K.V_T5,
                     K.V_P5, K.V_F_CORE, K.V_F_BYP, K.V_THRUST, K.V_RAM_DRAG, K.V_BLEED, K.V_W7,
                     K.V_W17, K.V_PW_FAN, K.V_PW_BOOST, K.V_PW_HPC, K.V_PW_HPT, K.V_PW_LPT,
                     K.V_OFFTAKE, K.V_PAR_LP, K.V_PAR_HP, K.V_PR_F, K.V_PR_C, K.V_PR_H, K.V_PR_L,
                     K.V_RESIDUAL, K.V_OFF_MAP, K.V_ENERGY])


class _Eval(NamedTuple):
    err: tuple
    out: TurbofanOutputs
    n1dot: float
    n2dot: float
    qpc: float
    hl_hpt: float
    hl_lpt: float
    idx_hpt: tuple
    idx_lpt: tuple
    tm_steady: float


class TurbofanEngine:
    kind = "turbofan"
    spools = 2
    capabilities = Capabilities(offtake=True, balance_stats=True)
    extra_columns = ("bpr", "opr", "thrust_core_lbf", "thrust_bypass_lbf", "n1_rpm", "n2_rpm",
                     "n1dot_rpm_s", "n2dot_rpm_s", "w2_lbm_s", "p3_psia", "t3_degR", "t4_degR",
                     "t41_degR", "t45_degR", "t5_degR", "p5_psia", "ram_drag_lbf",
                     "bleed_lbm_s", "fan_pr", "hpc_pr", "hpt_pr", "lpt_pr", "residual_max",
                     "passes", "off_map")

    def __init__(self, params: TurbofanParams) -> None:
        self.p = params

    @property
    def running_model(self) -> "TurbofanEngine":
        return self

    # ----------------------------------------------------------------- lever
    lever_range = (0.0, 1.0)                # the native lever is the throttle, 0..1

    @property
    def lever_default(self) -> float:
        return self.p.lever_default

    def lever_from_throttle(self, throttle_norm: float) -> float:
        return throttle_norm

    def throttle_from_lever(self, lever: float) -> float:
        return lever

    def clamp_inputs(self, inp: EngineInputs) -> tuple[EngineInputs, list[str]]:
        p = self.p
        p2_lo, p2_hi, t2_lo, t2_hi, pa_lo, pa_hi = p.input_ranges
        f, c, ld = inp.flight, inp.command, inp.loads
        if 0.0 <= c.lever <= 1.0 and p2_lo <= f.p2_psia <= p2_hi \
                and t2_lo <= f.t2_degR <= t2_hi and pa_lo <= f.pamb_psia <= pa_hi \
                and 0.0 <= ld.bleed_frac <= p.bleed_max_frac \
                and 0.0 <= ld.offtake_hp <= p.offtake_max_hp:
            return inp, []                 # inside every range: as given (the per-frame path)
        msgs: list[str] = []

        def lim(name, v, lo, hi, unit=""):
            return limit(msgs, name, v, lo, hi, unit)

        lever = lim("throttle", c.lever, 0.0, 1.0)
        flight = f._replace(p2_psia=lim("p2", f.p2_psia, p2_lo, p2_hi, " psia"),
                            t2_degR=lim("t2", f.t2_degR, t2_lo, t2_hi, " degR"),
                            pamb_psia=lim("pamb", f.pamb_psia, pa_lo, pa_hi, " psia"))
        loads = Loads(lim("bleed", ld.bleed_frac, 0.0, p.bleed_max_frac),
                      lim("offtake", ld.offtake_hp, 0.0, p.offtake_max_hp, " hp"))
        return inp._replace(flight=flight, command=c._replace(lever=lever), loads=loads), msgs

    # ----------------------------------------------------------------- cycle
    def evaluate(self, x, n1: float, n2: float, wf_pph: float, tm: float, hl_h: float,
                 hl_l: float, idx_h, idx_l, inp: EngineInputs, steady: bool = False,
                 stations: dict | None = None) -> _Eval:
        """The cycle at balance independents x, speeds, fuel flow and lagged quantities: the six
        continuity errors, derivatives, next lagged values and the outputs (the kernel
        turbofan_kernel.cycle). steady: heat soak off (metal at the mean gas temperature), turbine
        curves bisected, not stepped. stations: a dict that receives every station value (for the
        low-speed model's anchor). A point off the maps raises ValueError."""
        v = np.empty(K.N_STATIONS)
        r = K.cycle(self.p.packed, np.array(x, dtype=np.float64), float(n1), float(n2),
                    float(wf_pph), float(tm), float(hl_h), float(hl_l), tuple(idx_h),
                    tuple(idx_l), _inputs(inp), health_vector(inp.health), bool(steady), v)
        return self._eval(v, r, inp, stations)

    def _eval(self, v, r, inp, stations=None) -> _Eval:
        if not np.all(np.isfinite(v[:N_BAL])):
            raise ValueError(f"{self.p.name}: the cycle left its maps")
        if stations is not None:
            stations.update(zip(K.STATIONS, v.tolist()))
        out = self._outputs(v, inp.command.lever, 0)
        return _Eval(tuple(v[:N_BAL].tolist()), out, out.n1dot_rpm_s, out.n2dot_rpm_s,
                     float(v[K.V_QPC]), r[0], r[1], r[2], r[3], float(v[K.V_T_MEAN]))

    @staticmethod
    def _outputs(v, lever: float, passes: int) -> TurbofanOutputs:
        """The outputs record of a station vector."""
        vals = v[_OUT_IDX].tolist()
        return tuple.__new__(TurbofanOutputs, (lever, "run", *vals[:-2], passes,
                                               vals[-2] != 0.0, vals[-1], False, True))

    # ----------------------------------------------------------------- balance
    def jacobian(self, x, n1, n2, wf, tm, hl_h, hl_l, idx_h, idx_l, inp, steady=False):
        jac = np.empty((N_BAL, N_BAL))
        v = np.empty(K.N_STATIONS)
        r = K.jacobian(self.p.packed, np.array(x, dtype=np.float64), float(n1), float(n2),
                       float(wf), float(tm), float(hl_h), float(hl_l), tuple(idx_h),
                       tuple(idx_l), _inputs(inp), health_vector(inp.health), bool(steady), jac, v)
        if not r[4]:
            raise ValueError(f"{self.p.name}: the cycle left its maps")
        return jac, self._eval(v, r, inp)

    def step(self, s: TurbofanState, inp: EngineInputs, dt_s: float):
        p = self.p
        try:
            if dt_s > p.max_step_s * (1.0 + 1e-9):
                n = math.ceil(dt_s / p.max_step_s - 1e-9)
                for _ in range(n):
                    s, out = self._step(s, inp, dt_s / n)
                return s, out
            return self._step(s, inp, dt_s)
        except OFF_MAP + (np.linalg.LinAlgError,):
            return self._recover(s, inp, dt_s)

    def _recover(self, s: TurbofanState, inp: EngineInputs, dt_s: float):
        """A step that cannot be balanced (after an abrupt change of the engine face, or inputs
        that admit no flow): restart the balance from the design independents with a fresh
        Jacobian at the current speeds and fuel; failing that, hold the last state. Either way
        the step is flagged off_map; the model never raises."""
        p = self.p
        try:
            x = p.x_design
            for _ in range(12):
                jac, ev = self.jacobian(x, s.n1_rpm, s.n2_rpm, s.wf_pph, s.tm_burner_degR,
                                        p.hl_hpt_design, p.hl_lpt_design, p.idx_hpt_design,
                                        p.idx_lpt_design, inp, True)
                if ev.out.residual_max < 1e-6:
                    break
                x = self._limited(x, (_inverse(jac) @ np.array(ev.err)).tolist())
            out = ev.out._replace(off_map=True)
            new = s._replace(w=balance_buffer(x, jac, _inverse(jac)), hl_hpt=ev.hl_hpt,
                             hl_lpt=ev.hl_lpt, idx_hpt=ev.idx_hpt, idx_lpt=ev.idx_lpt,
                             n1dot_rpm_s=0.0, n2dot_rpm_s=0.0, p3_psia=out.p3_psia,
                             egt_degR=out.t45_degR, last_out=out)
            return new, out
        except OFF_MAP + (np.linalg.LinAlgError,):
            return s, s.last_out._replace(off_map=True)

    def _step(self, s: TurbofanState, inp: EngineInputs, dt_s: float):
        """Integrate speeds and metal temperature over the step (derivatives at its start), run
        the control at the new time, then balance the cycle there with a fixed number of passes:
        the kernel turbofan_kernel.run_step."""
        p = self.p
        fa, c, sn = inp.faults, inp.command, inp.sensed
        faulted = fa is not NO_FAULTS
        fl, ld = inp.flight, inp.loads
        w = np.empty(K.N_W)
        n1, n2, tm, wf, ru, trim, elapsed, qpc, hl_h, hl_l, idx_h, idx_l, status = K.run_step(
            p.packed, p.control.packed, s.n1_rpm, s.n2_rpm, s.n1dot_rpm_s, s.n2dot_rpm_s,
            s.tm_burner_degR, s.qpc_btu_s, s.hl_hpt, s.hl_lpt, s.idx_hpt, s.idx_lpt, s.w,
            s.wf_pph, s.ctrl_ru, s.p3_psia, s.egt_degR, s.ctrl_elapsed_s, s.ctrl_trim,
            fl.p2_psia, fl.t2_degR, fl.pamb_psia, fl.v0_ft_s, ld.bleed_frac, ld.offtake_hp,
            fa.lp_drag_lbf_ft, fa.hp_drag_lbf_ft, health_vector(inp.health),
            TRUE_SENSED if sn is TRUE_SENSORS else sensed_vector(sn), float(c.lever),
            bool(c.on_ground), bool(c.approach), float(fl.mach),
            faulted and fa.n1_control_lost, faulted, fa.fuel_scale, fa.fuel_max_pph, dt_s, w)
        if status >= 2:
            raise ValueError(f"{p.name}: the balance left the maps")
        vals = w[K.W_OUT:].tolist()
        out = tuple.__new__(TurbofanOutputs, (
            c.lever, "run", *vals[:-2], p.balance_passes + (N_BAL + 1 if status == 1 else 0),
            vals[-2] != 0.0, vals[-1], False, True))
        new = tuple.__new__(TurbofanState, (n1, n2, out.n1dot_rpm_s, out.n2dot_rpm_s, tm, qpc,
                                            hl_h, hl_l, idx_h, idx_l, w, wf, ru,
                                            out.p3_psia, out.t45_degR, out, elapsed, trim))
        return new, out

    def _limited(self, x, dx):
        """x - dx with the step scaled so that no independent moves more than its limit (the
        kernel turbofan_kernel.limited)."""
        out = np.empty(N_BAL)
        K.limited(self.p.packed, np.array(x, dtype=np.float64), np.array(dx, dtype=np.float64),
                  out)
        return tuple(out.tolist())

    def converged(self, s: TurbofanState, inp: EngineInputs, tol: float = 1e-10,
                  max_iter: int = 50):
        """The fully converged balance at the state's speeds, fuel and lagged values (Newton with
        a fresh Jacobian): the reference the fixed-pass solution is checked against."""
        x = s.x
        for _ in range(max_iter):
            jac, ev = self.jacobian(x, s.n1_rpm, s.n2_rpm, s.wf_pph, s.tm_burner_degR, s.hl_hpt,
                                    s.hl_lpt, s.idx_hpt, s.idx_lpt, inp)
            if ev.out.residual_max < tol:
                return ev.out
            x = tuple((np.array(x) - _inverse(jac) @ np.array(ev.err)).tolist())
        raise RuntimeError(f"{self.p.name}: balance did not converge")

    def rebalance(self, s: TurbofanState, inp: EngineInputs, tol: float = 1e-9):
        """The state with its cycle balanced at its own speeds, fuel and metal temperature, the
        turbine loss guesses at their fixed point (as a few steps into any transient): for
        starting this model from another's state, and for the transfer-function generator.
        Newton from the state's independents; from the design point's if that fails."""
        for x0 in (s.x, self.p.x_design):
            try:
                with np.errstate(all="ignore"):
                    return self._rebalance(s._replace(w=balance_buffer(x0, s.jac, s.jinv)), inp,
                                       tol)
            except OFF_MAP + (np.linalg.LinAlgError, RuntimeError):
                continue
        raise RuntimeError(f"{self.p.name}: no balance at these speeds and fuel")

    def _rebalance(self, s, inp, tol):
        x, hl_h, hl_l = s.x, s.hl_hpt, s.hl_lpt
        for _ in range(60):
            for _ in range(40):
                jac, ev = self.jacobian(x, s.n1_rpm, s.n2_rpm, s.wf_pph, s.tm_burner_degR, hl_h,
                                        hl_l, s.idx_hpt, s.idx_lpt, inp)
                if ev.out.residual_max < tol:
                    break
                x = self._damped(x, (_inverse(jac) @ np.array(ev.err)).tolist(), ev, s, hl_h,
                                 hl_l, inp)
            else:
                raise RuntimeError("balance did not converge")
            if abs(ev.hl_hpt - hl_h) < 1e-10 and abs(ev.hl_lpt - hl_l) < 1e-10:
                out = ev.out._replace(passes=0)
                new = s._replace(w=balance_buffer(x, jac, _inverse(jac)), hl_hpt=ev.hl_hpt,
                                 hl_lpt=ev.hl_lpt, idx_hpt=ev.idx_hpt, idx_lpt=ev.idx_lpt,
                                 n1dot_rpm_s=ev.n1dot, n2dot_rpm_s=ev.n2dot, qpc_btu_s=ev.qpc,
                                 p3_psia=out.p3_psia, egt_degR=out.t45_degR, last_out=out)
                return new, out
            hl_h, hl_l = ev.hl_hpt, ev.hl_lpt
        raise RuntimeError("turbine loss guesses did not converge")

    def _damped(self, x, dx, ev, s, hl_h, hl_l, inp):
        """The Newton step of a rebalance, halved until the largest continuity error falls (a
        full step that overshoots can cycle between two points: seen at a cold-day hand-up
        from the low-speed model, HPT pressure ratio 2.78 <-> 3.08)."""
        r0 = ev.out.residual_max
        x_full = self._limited(x, dx)              # the step within its limits, then halved
        for k in range(6):
            f = 0.5 ** k
            x_new = tuple(a + f * (b - a) for a, b in zip(x, x_full))
            try:
                r = self.evaluate(x_new, s.n1_rpm, s.n2_rpm, s.wf_pph, s.tm_burner_degR, hl_h,
                                  hl_l, s.idx_hpt, s.idx_lpt, inp).out.residual_max
            except OFF_MAP:
                continue
            if r < r0:
                return x_new
        return x_full

    # ----------------------------------------------------------------- steady state
    def initial_state(self, inp: EngineInputs, *, running: bool = True, tol: float = 1e-10):
        with np.errstate(all="ignore"):          # trial points off the maps are rejected anyway
            return self._initial_state(inp, running, tol)

    def _initial_state(self, inp: EngineInputs, running: bool, tol: float):
        """Steady state at this flight condition and throttle, solved directly: Newton on the six
        continuity errors, both spool accelerations, the governing control loop's error and the
        turbine loss fixed points, with the control's limiters as an active set."""
        if not running:
            raise ValueError(f"{self.p.name}: an engine at rest needs the sub-idle regimes, "
                             "which this model does not have yet")
        p = self.p
        # unknowns: x (6), n1, n2, wf, hl_hpt, hl_lpt
        # continuation from the design point (sea-level static, take-off), where the solution is
        # known exactly, to the requested condition: each intermediate steady state is the next
        # one's starting point (a path in the operating condition, not a march in time)
        # (health too: from new to the engine's)
        d_inp = engine_inputs(1.0, P_SL_PSIA * p.inlet_recovery, T_SL_DEGR, P_SL_PSIA, 0.0)
        z = list(p.x_design) + [p.n1_design_rpm, p.n2_design_rpm, p.wf_design_pph,
                                p.hl_hpt_design, p.hl_lpt_design]
        if inp == d_inp:
            return self._state_at(z, inp, "n1")
        fl, ld = inp.flight, inp.loads
        a_vec = (1.0, d_inp.flight.p2_psia, T_SL_DEGR, P_SL_PSIA, 0.0, 0.0, 0.0)
        b_vec = (inp.command.lever, fl.p2_psia, fl.t2_degR, fl.pamb_psia, fl.v0_ft_s,
                 ld.bleed_frac, ld.offtake_hp)
        try:
            z, loop = self._continued(z, "n1", a_vec, b_vec, inp, tol)
        except RuntimeError:
            # the straight path crosses a point where no steady state converges (near idle at
            # high Mach, where the governing loop changes): the flight condition first at the
            # design lever, then the lever
            mid_vec = (a_vec[0],) + b_vec[1:]
            z, loop = self._continued(z, "n1", a_vec, mid_vec, inp, 1e-8)
            z, loop = self._continued(z, loop, mid_vec, b_vec, inp, tol)
        return self._state_at(z, inp, loop)

    def _continued(self, z, loop, a_vec, b_vec, inp, tol):
        """Steady states along the straight path from the inputs a_vec to b_vec (lever, P2, T2,
        Pamb, V0, bleed, offtake; health from new to inp's), each the next one's starting point:
        (z, loop) at b_vec."""
        fl = inp.flight
        health = inp.health
        f, df = 0.0, 1.0 / 12.0
        while f < 1.0 - 1e-12:
            f_new = min(1.0, f + df)
            lev, p2, t2, pamb, v0, bleed, offtake = (a + f_new * (b - a)
                                                     for a, b in zip(a_vec, b_vec))
            h = health if health is NEW else Health(*(1.0 + f_new * (v - 1.0) for v in health))
            mid = engine_inputs(lev, p2, t2, pamb, v0, fl.mach, bleed_frac=bleed,
                                offtake_hp=offtake, health=h, on_ground=inp.command.on_ground,
                                approach=inp.command.approach)
            try:
                z, loop = self._steady_point(z, mid, loop, tol if f_new >= 1.0 else 1e-8)
            except RuntimeError:
                if df < 1.0 / 400.0:
                    raise
                df *= 0.5              # a kink or a governor change inside: shorter steps
                continue
            f = f_new
            df = min(1.0 / 12.0, df * 1.5)
        return z, loop

    def _steady_point(self, z0, inp, loop0, tol):
        """Steady state near z0 with the governing loop that the control's selection admits."""
        p = self.p
        c = p.control
        order = [loop0] + [lp for lp in c.steady_loops() if lp != loop0]
        last_err = None
        for loop in order:
            try:
                z = self._steady_solve(z0, inp, loop, tol)
            except RuntimeError as exc:
                last_err = exc
                continue
            _, ev = self._steady_residuals(z, inp, loop)
            if ev.out.n2_rpm < STEADY_N2_MIN_FRAC_OF_IDLE * c.idle_n2_pct(inp) / 100.0 \
                    * p.n2_design_rpm:
                # far below idle: a spurious root of the maps (fuel at its acceleration limit
                # with the core stalled, bypass ratio near 80): the low-speed model's domain
                last_err = RuntimeError(f"a root at N2 {ev.out.n2_pct:.1f} %, below idle")
                continue
            if c.steady_admissible(loop, inp, ev.out, p.n1_design_rpm, p.n2_design_rpm):
                return list(z), loop
        raise RuntimeError(f"{p.name}: no steady state found at {inp.describe()}"
                           + (f" ({last_err})" if last_err else ""))

    def _steady_residuals(self, z, inp, loop):
        p = self.p
        z = [float(v) for v in z]         # Python floats: an off-map trial raises, not warns
        x = tuple(z[:6])
        n1, n2, wf, hl_h, hl_l = z[6:]
        ev = self.evaluate(x, n1, n2, wf, 0.0, hl_h, hl_l, p.idx_hpt_design, p.idx_lpt_design,
                           inp, steady=True)
        o = ev.out
        r = list(ev.err) + [ev.n1dot / 1000.0, ev.n2dot / 1000.0,
                            p.control.steady_error(loop, inp, o, p.n1_design_rpm,
                                                   p.n2_design_rpm),
                            (ev.hl_hpt - hl_h) * 100.0, (ev.hl_lpt - hl_l) * 100.0]
        return np.array([float(v) for v in r]), ev      # a complex value (off map) raises here

    def _steady_solve(self, z0, inp, loop, tol):
        try:
            return newton(lambda z: self._steady_residuals(z, inp, loop)[0], z0, tol, accept=1e-7)
        except RuntimeError as exc:
            raise RuntimeError(f"{self.p.name}: {exc}") from None

    def _state_at(self, z, inp, loop):
        p = self.p
        x = tuple(float(v) for v in z[:6])
        n1, n2, wf, hl_h, hl_l = (float(v) for v in z[6:])
        ev = self.evaluate(x, n1, n2, wf, 0.0, hl_h, hl_l, p.idx_hpt_design, p.idx_lpt_design,
                           inp, steady=True)
        tm = ev.tm_steady
        jac, ev = self.jacobian(x, n1, n2, wf, tm, hl_h, hl_l, ev.idx_hpt, ev.idx_lpt, inp)
        out = ev.out._replace(passes=0)
        s = TurbofanState(n1, n2, ev.n1dot, ev.n2dot, tm, ev.qpc, hl_h, hl_l, ev.idx_hpt,
                          ev.idx_lpt, balance_buffer(x, jac, _inverse(jac)), wf, wf / out.p3_psia,
                          out.p3_psia, out.t45_degR, out, 0.0,
                          p.control.steady_trim(loop, inp, out, p.n1_design_rpm,
                                                p.n2_design_rpm))
        return s, out
