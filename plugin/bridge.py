"""JSBSim property bridge: the only module that knows property names (docs/ICD.md lists them).

Every property is created (or looked up) once, when the bridge is built, before the runscript is
loaded, so that script <set> and <condition> elements can use them; the frame then reads and writes
through the cached property nodes, never through property strings.
"""

from __future__ import annotations

from dataclasses import dataclass

# Per engine i. (name pattern, direction, unit, range, meaning) -- the ICD's table, as data.
ENGINE_COMMANDS = (
    ("fcs/throttle-cmd-norm[{i}]", "in", "-", "0..1", "throttle lever"),
    ("propulsion/engine[{i}]/cutoff-cmd", "in", "-", "0/1", "fuel lever: 1 = fuel off"),
    ("propulsion/engine[{i}]/starter-cmd", "in", "-", "0/1", "starter switch"),
    ("propulsion/engine[{i}]/ignition-cmd", "in", "-", "0/1", "ignition switch"),
    ("propulsion/engine[{i}]/set-running", "in", "-", "0/1",
     "1 before or at the first frame: the engine starts running, balanced at its throttle"),
)
ENGINE_OUTPUTS = (
    ("propulsion/engine[{i}]/n1", "out", "%", "0..130", "fan (low-pressure) spool speed"),
    ("propulsion/engine[{i}]/n2", "out", "%", "0..130", "core (high-pressure) spool speed"),
    ("propulsion/engine[{i}]/thrust-lbs", "out", "lbf", "-20000..80000",
     "net thrust along the thrust axis"),
    ("propulsion/engine[{i}]/fuel-flow-rate-pps", "out", "lbm/s", "0..10", "fuel flow"),
    ("propulsion/engine[{i}]/fuel-flow-pph", "out", "lbm/h", "0..30000", "fuel flow"),
    ("propulsion/engine[{i}]/egt-degC", "out", "degC", "-60..1200", "exhaust gas temperature"),
    ("propulsion/engine[{i}]/running", "out", "-", "0/1", "engine running (burning)"),
    ("propulsion/engine[{i}]/phase", "out", "-", "0..9", "regime code (see the table below)"),
    ("propulsion/engine[{i}]/model", "out", "-", "0/1", "engine model: 0 aerothermo, 1 TF"),
)
FORCE = ("external_reactions/engine{i}/magnitude", "out", "lbf", "-20000..80000",
         "force applied by JSBSim at the engine location along its thrust axis")
FLIGHT_INPUTS = (
    ("atmosphere/P-psf", "in", "lbf/ft2", "-", "ambient static pressure"),
    ("atmosphere/T-R", "in", "degR", "-", "ambient static temperature"),
    ("velocities/mach", "in", "-", "0..3", "flight Mach number"),
    ("velocities/vt-fps", "in", "ft/s", "-", "true airspeed (ram drag)"),
)
TANK = ("propulsion/tank[{j}]/contents-lbs", "in/out", "lbm", "0..capacity",
        "feed-tank contents: each frame's burn is drawn from it")
SIMULATION = (
    ("simulation/plugin-trim", "in", "-", "0/1",
     "1 before or at the first frame: the plug-in trims for level flight at the initial condition"),
)
AUTOPILOT = (
    ("ap/altitude-hold", "in", "-", "0/1", "altitude hold on the elevator (B747P autopilot)"),
    ("ap/heading-hold", "in", "-", "0/1", "heading hold through bank, sideslip-zeroing rudder"),
    ("ap/altitude-setpoint-ft", "in/out", "ft", "0..45000",
     "held altitude; 0 = the altitude at engagement (the plug-in latches it)"),
    ("ap/heading-setpoint-deg", "in/out", "deg", "0..360",
     "held heading (360 for north); 0 = the heading at engagement (the plug-in latches it)"),
)
TRIM_PROPERTIES = ("ic/alpha-deg", "ic/gamma-deg", "fcs/pitch-trim-cmd-norm",
                   "accelerations/udot-ft_sec2", "accelerations/wdot-ft_sec2",
                   "accelerations/qdot-rad_sec2")
AIRCRAFT_OUTPUTS = ("velocities/vg-fps", "velocities/vc-kts", "position/h-sl-ft",
                    "attitude/psi-deg", "velocities/r-rad_sec", "inertia/weight-lbs")
from .cycle.fullrange import PHASE_CODES as PHASES   # regime codes (docs/ICD.md)
PLUGIN_PREFIXES = ("propulsion/engine[", "external_reactions/engine", "fcs/throttle-cmd-norm[",
                   "ap/")


def icd_names(n_engines: int, n_tanks: int = 64) -> set[str]:
    """Every property name of the ICD for this many engines."""
    names = {p.format(i=i) for i in range(n_engines)
             for p, *_ in ENGINE_COMMANDS + ENGINE_OUTPUTS + (FORCE,)}
    names |= {p for p, *_ in FLIGHT_INPUTS + SIMULATION + AUTOPILOT}
    names |= {TANK[0].format(j=j) for j in range(n_tanks)}
    return names


def unknown_plugin_properties(names, n_engines: int) -> list[str]:
    """Names that claim the plug-in's property space (engines, their forces and throttles) but
    are not in the ICD; JSBSim's own properties are not the bridge's business."""
    known = icd_names(n_engines)
    return sorted(n for n in set(names) if n.startswith(PLUGIN_PREFIXES) and n not in known)


@dataclass
class EngineNodes:
    throttle: object
    cutoff: object
    starter: object
    ignition: object
    set_running: object
    outputs: tuple
    force: object
    tank: object


class Bridge:
    def __init__(self, fdm, feed_tanks: list[int]) -> None:
        pm = fdm.get_property_manager()

        def node(name: str):
            return pm.get_node(name, True)

        self.engines = []
        for i, tank in enumerate(feed_tanks):
            cmds = [node(p.format(i=i)) for p, *_ in ENGINE_COMMANDS]
            self.engines.append(EngineNodes(*cmds, tuple(node(p.format(i=i))
                                                        for p, *_ in ENGINE_OUTPUTS),
                                            node(FORCE[0].format(i=i)),
                                            node(TANK[0].format(j=tank))))
        self.flight = tuple(node(p) for p, *_ in FLIGHT_INPUTS)
        self.trim_request = node(SIMULATION[0][0])
        self.ap: tuple = ()              # declared by the aircraft's autopilot system
        self._ap_engaged = [False, False]
        self._h = node("position/h-sl-ft")
        self._psi = node("attitude/psi-deg")
        self.trim_nodes = tuple(node(p) for p in TRIM_PROPERTIES)
        self.aircraft = tuple(node(p) for p in AIRCRAFT_OUTPUTS)
        self._pm = pm
        self.tanks: tuple = ()

    def after_load(self) -> None:
        """The aircraft's tanks and autopilot properties, once the model is loaded."""
        names = [TANK[0].format(j=j) for j in range(64)]
        self.tanks = tuple(self._pm.get_node(n, False) for n in names if self._pm.hasNode(n))
        if all(self._pm.hasNode(p) for p, *_ in AUTOPILOT):
            self.ap = tuple(self._pm.get_node(p, False) for p, *_ in AUTOPILOT)

    def fuel_total_lbs(self) -> float:
        return sum(n.get_double_value() for n in self.tanks)

    def flight_condition(self) -> tuple[float, float, float, float]:
        """Ambient pressure (psia), temperature (degR), Mach, true airspeed (ft/s)."""
        p, t, m, v = (n.get_double_value() for n in self.flight)
        return p / 144.0, t, m, v

    def throttle(self, i: int) -> float:
        return self.engines[i].throttle.get_double_value()

    def commands(self, i: int) -> tuple[float, bool, bool, bool, bool]:
        e = self.engines[i]
        return (e.throttle.get_double_value(), e.cutoff.get_double_value() >= 0.5,
                e.starter.get_double_value() >= 0.5, e.ignition.get_double_value() >= 0.5,
                e.set_running.get_double_value() >= 0.5)

    def write(self, i: int, out, model_code: int) -> None:
        e = self.engines[i]
        wf_pph = out.fuel_flow_pph
        vals = (out.n1_pct, out.n2_pct, out.thrust_lbf, wf_pph / 3600.0, wf_pph,
                out.egt_degR / 1.8 - 273.15, 1.0 if out.phase == "run" else 0.0,
                float(PHASES.get(out.phase, 0)),
                float(model_code))
        for n, v in zip(e.outputs, vals):
            n.set_double_value(v)
        e.force.set_double_value(out.thrust_lbf)

    def burn(self, i: int, lbm: float) -> float:
        """Draw lbm from the engine's feed tank; returns what the tank had to give."""
        n = self.engines[i].tank
        have = n.get_double_value()
        take = min(have, lbm)
        n.set_double_value(have - take)
        return take

    def ap_modes(self) -> tuple[float, float]:
        if not self.ap:
            return 0.0, 0.0
        return self.ap[0].get_double_value(), self.ap[1].get_double_value()

    def latch_autopilot(self) -> None:
        """On engagement, a setpoint of 0 takes the current altitude or heading."""
        if not self.ap:
            return
        alt_hold, hdg_hold, alt_set, hdg_set = self.ap
        for k, (hold, setp, now) in enumerate(((alt_hold, alt_set, self._h),
                                               (hdg_hold, hdg_set, self._psi))):
            on = hold.get_double_value() >= 0.5
            if on and not self._ap_engaged[k] and setp.get_double_value() == 0.0:
                setp.set_double_value(now.get_double_value())
            self._ap_engaged[k] = on

    def set_trim_state(self, alpha_deg: float, trim_norm: float, thrust_lbf: float) -> None:
        a, g, trim = self.trim_nodes[:3]
        a.set_double_value(alpha_deg)
        g.set_double_value(0.0)
        trim.set_double_value(trim_norm)
        for e in self.engines:
            e.force.set_double_value(thrust_lbf)

    def body_accelerations(self) -> tuple[float, float, float]:
        return tuple(n.get_double_value() for n in self.trim_nodes[3:])

    def set_throttle(self, i: int, throttle: float) -> None:
        self.engines[i].throttle.set_double_value(throttle)

    def aircraft_state(self) -> tuple[float, ...]:
        return tuple(n.get_double_value() for n in self.aircraft)
