"""The engine contract: value types exchanged between engine models and their hosts, the phase
codes, and the protocol every engine model satisfies.

Inputs are split into what they are: the flight condition at the engine, the crew's commands, the
loads taken from the engine, what the aircraft supplies to it (fuel, start air), the health of its
components and what its control's sensors read. `Health` and `Sensed` are neutral by default: a
new engine with true sensors. Every model returns its own detail record from `step`; `outputs()`
turns it into the one common record the hosts use (bridge, recording, CSV, summaries).
"""

from __future__ import annotations

import math
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

# ------------------------------------------------------------------------------ phase codes
# code = position; also the JSBSim property propulsion/engine[i]/phase (docs/ICD.md)
PHASES = ("off", "crank", "lightoff", "start", "run", "windmill", "rundown")
PHASE_CODES = {name: i for i, name in enumerate(PHASES)}


# ------------------------------------------------------------------------------ the aircraft's side
class Ambient(NamedTuple):
    """The free stream at the aircraft: static pressure and temperature, Mach, true airspeed."""
    pamb_psia: float
    tamb_degR: float
    mach: float
    v_ft_s: float


class Controls(NamedTuple):
    """The crew's controls of one engine as the cockpit gives them (throttle 0..1; reverser:
    0 stowed, above 0 deploy, deployed 0..1 from reverse idle to maximum reverse)."""
    throttle_norm: float
    cutoff: bool = False
    starter: bool = False
    ignition: bool = False
    reverser_cmd_norm: float = 0.0
    autostart: bool = False
    fire_handle: bool = False     # pulled: fuel and bleed shut off, the bottles armed
    fire_bottles: int = 0         # bottles discharged into this engine's nacelle (0, 1, 2)


class AircraftSide(NamedTuple):
    """What the aircraft tells the engines' systems: on the ground (weight on wheels or radio
    altitude below 10 ft), at rest on the ground (a ground cart can be connected), and the
    pneumatic sources the crew has selected (engine_bleed: per engine; None: every engine's
    bleed valve open, the normal in-flight configuration), and whether the airplane selects the
    EECs' approach idle (landing flaps or gear down in the air, held a few seconds after
    touchdown: plugin/propulsion.py)."""
    on_ground: bool = False
    at_rest: bool = False
    apu_bleed: bool = True
    ground_air: bool = False
    engine_bleed: tuple | None = None
    approach: bool = False


# ------------------------------------------------------------------------------ inputs
class FlightCondition(NamedTuple):
    """At the engine: engine-face total pressure and temperature (after the inlet), the ambient
    static pressure the nozzles exhaust into, flight speed (ram drag) and Mach number."""
    p2_psia: float
    t2_degR: float
    pamb_psia: float
    v0_ft_s: float = 0.0
    mach: float = 0.0


class EngineCommand(NamedTuple):
    """The crew's controls for one engine. lever: the engine-native power lever (gexx: PLA, a
    corrected-speed demand in %, 70..100; turbofans: 0..1). starter: open the start valve (it
    closes by itself at cut-out). cutoff: fuel lever at cutoff. on_ground and approach: the
    airplane's discretes the EEC reads for its idle (weight on wheels: ground idle, else flight
    idle; approach idle selected: flaps in a landing position or gear down). An engine given no
    airplane (a bare model) is on the ground: ground idle, as an engine on a test bed."""
    lever: float
    starter: bool = False
    ignition: bool = False
    cutoff: bool = False
    on_ground: bool = True
    approach: bool = False


class Loads(NamedTuple):
    """What the aircraft takes from the engine: customer bleed as a fraction of compressor flow,
    shaft power from the (HP) spool for accessories (generators, pumps)."""
    bleed_frac: float = 0.0
    offtake_hp: float = 0.0


class Supply(NamedTuple):
    """What the aircraft supplies to the engine: fuel at its inlet (False: the feed tank is dry,
    nothing reaches the engine whatever the fuel lever says), start-air duct pressure (APU,
    ground cart or cross-bleed; None: the start system's normal supply)."""
    fuel: bool = True
    start_air_psia: float | None = None


class Health(NamedTuple):
    """Component health scalars, 1.0 = new. *_eff multiplies the component's map efficiency,
    *_flow its corrected-flow capacity (turbines: their flow function). A single-spool turbojet
    (GEXX) reads hpc_* for its compressor and hpt_* for its turbine. Nozzle scalars multiply the
    nozzle throat areas; burner_eff the combustion efficiency."""
    fan_eff: float = 1.0
    fan_flow: float = 1.0
    booster_eff: float = 1.0
    booster_flow: float = 1.0
    hpc_eff: float = 1.0
    hpc_flow: float = 1.0
    hpt_eff: float = 1.0
    hpt_flow: float = 1.0
    lpt_eff: float = 1.0
    lpt_flow: float = 1.0
    burner_eff: float = 1.0
    core_nozzle_area: float = 1.0
    bypass_nozzle_area: float = 1.0


class Sensed(NamedTuple):
    """What the engine control's sensors read. None: the control reads the true value (the
    default); a number: the control reads that instead (a failed or biased sensor)."""
    n1_pct: float | None = None
    n2_pct: float | None = None
    p3_psia: float | None = None
    t2_degR: float | None = None
    egt_degR: float | None = None


class Faults(NamedTuple):
    """What malfunctions do to an engine model beyond its components' health and its control's
    sensors; neutral by default (plugin/malfunctions.py builds it; the models read it and never
    learn where it came from)."""
    fuel_scale: float = 1.0          # metered fuel / what the EEC commands (rollback < 1,
                                     # fluctuation about 1): the metering valve's error
    fuel_max_pph: float = math.inf   # what the engine-driven pump can deliver (pump failure)
    blowout: bool = False            # the burner cannot hold a flame while this lasts (flameout)
    igniters_failed: bool = False    # no spark: no light-off whatever the ignition switch says
    start_fuel_scale: float = 1.0    # the start schedule's Wf/P3 relative to nominal (hot start
                                     # rich > 1, hung start lean < 1)
    lp_drag_lbf_ft: float = 0.0      # extra friction torque on the LP / HP shaft (seizure,
    hp_drag_lbf_ft: float = 0.0      # bearing distress), at any speed above breakaway
    n1_control_lost: bool = False    # the EEC's N1 governor lost: alternate mode, governing N2
                                     # on the lever's schedule (its limiters stay)


class SensorFaults(NamedTuple):
    """Failure mode of each cockpit/EEC sensor chain: MAVLink FAILURE_TYPE numbers (0 ok, 1 off,
    2 stuck, 3 garbage, 4 wrong, 5 slow, 6 delayed, 7 intermittent)."""
    n1: int = 0
    n2: int = 0
    egt: int = 0
    fuel_flow: int = 0
    oil_pressure: int = 0
    oil_temperature: int = 0
    oil_quantity: int = 0
    vibration: int = 0


class SystemFaults(NamedTuple):
    """What malfunctions do to the systems around an engine; neutral by default."""
    oil_leak_qt_per_min: float = 0.0
    oil_pump_health: float = 1.0       # 1 new, 0 no delivery
    oil_filter_clog: float = 0.0       # 0 clean, 1 blocked
    bearing_heat_btu_s: float = 0.0    # extra heat into the oil from a distressed bearing
    chip: bool = False                 # debris on the magnetic chip detector
    imbalance_n1: float = 0.0          # added rotor imbalance, vibration units at 100 % speed
    imbalance_n2: float = 0.0
    reverser_fails_deploy: bool = False
    reverser_fails_stow: bool = False
    reverser_unlock: bool = False      # locks released without command (uncommanded deploy)
    start_valve_stuck_open: bool = False
    fire_intensity: float = 0.0        # nacelle fire, 0 none .. 1 the worst the catalogue offers
    fire_loops_failed: int = 0         # detector loops faulted: 1 fault message, 2 false warning
    fuel_leak_pph: float = 0.0         # lost from the feed tank (not seen by the flowmeter)
    starter_failed: bool = False       # the air-turbine starter gives no torque
    sensors: SensorFaults = SensorFaults()


NEW = Health()


_NEW_VECTOR = np.ones(len(Health._fields))


def health_vector(h: Health) -> np.ndarray:
    """A Health record as the kernels read it: a float64 array in the record's order."""
    return _NEW_VECTOR if h is NEW else np.array(h, dtype=np.float64)
TRUE_SENSORS = Sensed()
NO_FAULTS = Faults()
NO_SENSOR_FAULTS = SensorFaults()
NO_SYSTEM_FAULTS = SystemFaults()


class EngineEffects(NamedTuple):
    """What the active malfunctions do to one engine in a frame (plugin/malfunctions.py)."""
    health: Health = NEW
    faults: Faults = NO_FAULTS
    systems: SystemFaults = NO_SYSTEM_FAULTS
    egt_add_degR: float = 0.0     # pooled fuel burning behind the turbine (at the EGT probes)

    @property
    def acts_on_model(self) -> bool:
        """The engine model must carry it (a TF engine is moved to its aerothermo model)."""
        return self.health is not NEW or self.faults is not NO_FAULTS


NO_EFFECTS = EngineEffects()


class EngineInputs(NamedTuple):
    """Everything an engine model needs from outside for one step."""
    flight: FlightCondition
    command: EngineCommand
    loads: Loads = Loads()
    supply: Supply = Supply()
    health: Health = NEW
    sensed: Sensed = TRUE_SENSORS
    faults: Faults = NO_FAULTS

    def describe(self) -> str:
        """The condition in words, for messages."""
        f, c = self.flight, self.command
        return (f"lever {c.lever:g}, P2 {f.p2_psia:.3f} psia, T2 {f.t2_degR:.2f} degR, Pamb "
                f"{f.pamb_psia:.3f} psia, M{f.mach:.2f}")

    @property
    def fuel_on(self) -> bool:
        """Fuel reaches the burner's manifold: the fuel lever is open and the tank gives fuel."""
        return not self.command.cutoff and self.supply.fuel


def engine_inputs(lever: float, p2_psia: float, t2_degR: float, pamb_psia: float,
                  v0_ft_s: float = 0.0, mach: float = 0.0, *, bleed_frac: float = 0.0,
                  offtake_hp: float = 0.0, starter: bool = False, ignition: bool = False,
                  cutoff: bool = False, start_air_psia: float | None = None,
                  fuel: bool = True, health: Health = NEW, on_ground: bool = True,
                  approach: bool = False,
                  sensed: Sensed = TRUE_SENSORS, faults: Faults = NO_FAULTS) -> EngineInputs:
    """EngineInputs from flat keywords (tests, the engine command line, generators)."""
    return EngineInputs(FlightCondition(p2_psia, t2_degR, pamb_psia, v0_ft_s, mach),
                        EngineCommand(lever, starter, ignition, cutoff, on_ground, approach),
                        Loads(bleed_frac, offtake_hp), Supply(fuel, start_air_psia), health, sensed,
                        faults)


def with_lever(inp: EngineInputs, lever: float) -> EngineInputs:
    return inp._replace(command=inp.command._replace(lever=lever))


def with_command(inp: EngineInputs, **kw) -> EngineInputs:
    return inp._replace(command=inp.command._replace(**kw))


def with_loads(inp: EngineInputs, **kw) -> EngineInputs:
    return inp._replace(loads=inp.loads._replace(**kw))


# ------------------------------------------------------------------------------ outputs
class EngineOutputs(NamedTuple):
    """The common outputs of every engine model, whatever its type; `detail` is the model's own
    record (stations, powers, balance residuals). A new common field is added here and in
    outputs() below, and nowhere else: every model's detail record names it."""
    n1_pct: float
    n2_pct: float
    thrust_lbf: float
    fuel_flow_pph: float
    egt_degR: float
    p3_psia: float
    phase: str
    phase_code: int
    lit: bool
    starter_engaged: bool
    off_map: bool
    thrust_core_lbf: float        # net thrust of the core stream (each stream less its ram drag)
    thrust_bypass_lbf: float      # of the fan stream, its nozzle clear (0 for a turbojet)
    w_bypass_lbm_s: float         # the fan stream's flow (what a thrust reverser turns)
    w_core_lbm_s: float           # the core's inlet flow (customer bleed is a fraction of it)
    detail: object


def outputs(d) -> EngineOutputs:
    """The common record of a model's detail outputs."""
    return EngineOutputs(d.n1_pct, d.n2_pct, d.thrust_lbf, d.fuel_flow_pph, d.egt_degR,
                         d.p3_psia, d.phase, PHASE_CODES[d.phase], d.lit, d.starter_engaged,
                         d.off_map, d.thrust_core_lbf, d.thrust_bypass_lbf, d.w_bypass_lbm_s,
                         d.w_core_lbm_s, d)


# ------------------------------------------------------------------------------ the contract
class Capabilities(NamedTuple):
    """What an engine model can do, declared instead of probed."""
    low_speed: bool = False     # start from rest, windmill, rundown, relight (lowspeed.toml)
    time0: bool = False         # the seed's own one-pass TIME0 balance (GEXX)
    offtake: bool = False       # takes HP-shaft power offtake
    balance_stats: bool = False  # detail outputs carry passes and residual_max (bench)
    model_switch: bool = False  # can hand its state to the other model type of its engine


@runtime_checkable
class EngineModel(Protocol):
    """An engine model: immutable parameters, explicit state, a pure step."""
    kind: str                       # "gexx-turbojet" or "turbofan"
    spools: int
    capabilities: Capabilities
    extra_columns: tuple            # detail fields the engine command line writes
    lever_range: tuple
    lever_default: float

    def lever_from_throttle(self, throttle_norm: float) -> float: ...

    def throttle_from_lever(self, lever: float) -> float: ...

    def clamp_inputs(self, inp: EngineInputs) -> tuple[EngineInputs, list[str]]: ...

    def initial_state(self, inp: EngineInputs, *, running: bool = True): ...

    def step(self, state, inp: EngineInputs, dt_s: float): ...


class Sink:
    """What a flight feeds every frame: CSV, recording, metrics, printers."""

    def begin(self, flight: "object") -> None:
        """When added to the flight (its initial state is there)."""

    def frame(self, flight: "object") -> None:
        """After the frame's engine step and writes, before JSBSim's step."""

    def late_events(self, flight: "object", events: list) -> None:
        """Events known only at the end of the flight (a movement still in progress)."""

    def held_events(self, flight: "object", events: list) -> None:
        """Events said while no frame runs (the instructor's freeze) or after the last frame:
        by default taken as late events."""
        self.late_events(flight, events)

    def close(self) -> None:
        """At the end of the flight, or when it is interrupted."""


def limit(msgs: list[str], name: str, v: float, lo: float, hi: float, unit: str = "") -> float:
    """v held inside [lo, hi]; a message naming the limit is added when it is not."""
    if v < lo:
        msgs.append(f"{name} = {v:g}{unit} is below the minimum {lo:g}{unit}; set to {lo:g}")
        return lo
    if v > hi:
        msgs.append(f"{name} = {v:g}{unit} exceeds the maximum {hi:g}{unit}; set to {hi:g}")
        return hi
    return v
