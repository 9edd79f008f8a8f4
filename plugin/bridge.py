"""JSBSim property bridge: the only module that knows property names (docs/ICD.md lists them).

Every property is created (or looked up) once, when the bridge is built, before the runscript is
loaded, so that script <set> and <condition> elements can use them; the frame then reads and writes
through the cached property nodes, never through property strings.
"""

from __future__ import annotations

import math
import os
import re
import tempfile
import xml.etree.ElementTree as ET
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, NamedTuple

from .config import ConfigError
from .interfaces import PHASE_CODES
from .interfaces import AircraftSide, Ambient, Controls
from .malfunctions import Command, load_catalogue
from .units import FT_PER_M, KT_PER_FT_S

RUN = PHASE_CODES["run"]

# Per engine i. (name pattern, direction, unit, range, meaning) -- the ICD's table, as data.
ENGINE_COMMANDS = (
    ("fcs/throttle-cmd-norm[{i}]", "in", "-", "0..1", "throttle lever"),
    ("propulsion/engine[{i}]/cutoff-cmd", "in", "-", "0/1", "fuel lever: 1 = fuel off"),
    ("propulsion/engine[{i}]/starter-cmd", "in", "-", "0/1", "starter switch"),
    ("propulsion/engine[{i}]/ignition-cmd", "in", "-", "0/1", "ignition switch"),
    ("propulsion/engine[{i}]/set-running", "in", "-", "0/1",
     "1 before or at the first frame: the engine starts running, balanced at its throttle"),
    ("propulsion/engine[{i}]/autostart-cmd", "in", "-", "0/1",
     "autostart armed: the starter switch starts the EEC's whole start sequence"),
    ("fcs/reverser-cmd-norm[{i}]", "in", "-", "0..1",
     "thrust reverser: 0 stowed; above 0 deploy; deployed, reverse idle (0) to maximum (1)"),
    ("propulsion/engine[{i}]/fire-handle-cmd", "in", "-", "0/1",
     "fire handle pulled: that engine's fuel and bleed shut off, its bottles armed"),
    ("propulsion/engine[{i}]/fire-bottle-cmd", "in", "-", "0..2",
     "fire bottles discharged into that engine's nacelle (0, 1 or 2; with the handle pulled)"),
)
# one per catalogue entry (engines/malfunctions.toml) and engine: severity 0..1, sensor mode 1..7
# or loops 1..2; 0 clears. Written back by the plug-in when a malfunction ends by itself or is
# cleared by another source, so it always says what is active
MALFUNCTION = ("propulsion/engine[{i}]/malfunction/{id}", "in/out", "-", "0..1, mode",
               "the malfunction's severity (or sensor mode, loop count); 0 clears")
MALFUNCTION_MASK = ("propulsion/engine[{i}]/malfunctions-active", "out", "-", "bitmask",
                    "the active malfunctions: bit k = catalogue entry k (engines/malfunctions.toml)")
MALFUNCTION_POLL_S = 0.05     # the malfunction properties are read at the engine data bus rate
# what the systems around each engine give (plugin/installed.py): true values first, then the
# cockpit's (through the sensors), then the EICAS alerts (0/1)
SYSTEM_OUTPUTS = (
    ("propulsion/engine[{i}]/oil-pressure-psi", "out", "psi", "0..200", "oil pressure (true)"),
    ("propulsion/engine[{i}]/oil-temperature-degC", "out", "degC", "-60..200",
     "oil temperature at the supply pump inlet (true)"),
    ("propulsion/engine[{i}]/oil-quantity-qt", "out", "qt", "0..30", "oil in the tank (true)"),
    ("propulsion/engine[{i}]/reverser-position-norm", "out", "-", "0..1",
     "reverser sleeve: 0 stowed, 1 deployed"),
    ("propulsion/engine[{i}]/start-valve-open", "out", "-", "0..1", "start valve opening"),
    ("propulsion/engine[{i}]/indicated/n1", "out", "%", "0..130", "N1 as the EICAS shows it"),
    ("propulsion/engine[{i}]/indicated/n2", "out", "%", "0..130", "N2 as the EICAS shows it"),
    ("propulsion/engine[{i}]/indicated/egt-degC", "out", "degC", "-60..1200",
     "EGT through the thermocouples' lag"),
    ("propulsion/engine[{i}]/indicated/fuel-flow-pph", "out", "lbm/h", "0..30000",
     "fuel flow indication (lags about 2 s)"),
    ("propulsion/engine[{i}]/indicated/oil-pressure-psi", "out", "psi", "0..200",
     "oil pressure transmitter"),
    ("propulsion/engine[{i}]/indicated/oil-temperature-degC", "out", "degC", "-60..200",
     "oil temperature probe"),
    ("propulsion/engine[{i}]/indicated/oil-quantity-qt", "out", "qt", "0..30",
     "oil quantity (damped)"),
    ("propulsion/engine[{i}]/indicated/vibration-n1", "out", "units", "0..5",
     "fan vibration (AVM)"),
    ("propulsion/engine[{i}]/indicated/vibration-n2", "out", "units", "0..5",
     "core vibration (AVM)"),
    ("propulsion/engine[{i}]/indicated/egt-max-degC", "out", "degC", "-60..1200",
     "the highest indicated EGT remembered"),
    ("propulsion/engine[{i}]/alert/eng-fail", "out", "-", "0/1",
     "ENG FAIL: below sustainable idle in flight with fuel on"),
    ("propulsion/engine[{i}]/alert/oil-pressure-low", "out", "-", "0/1", "oil pressure low"),
    ("propulsion/engine[{i}]/alert/oil-temperature", "out", "-", "0/1",
     "oil temperature above its limit"),
    ("propulsion/engine[{i}]/alert/oil-filter-bypass", "out", "-", "0/1",
     "oil filter impending bypass"),
    ("propulsion/engine[{i}]/alert/reverser-unlocked", "out", "-", "0/1",
     "reverser unlocked and not deployed (amber REV)"),
    ("propulsion/engine[{i}]/alert/reverser-deployed", "out", "-", "0/1",
     "reverser deployed (green REV)"),
    ("propulsion/engine[{i}]/alert/starter-cutout", "out", "-", "0/1",
     "STARTER CUTOUT: the start valve open above the cut-out speed"),
    ("propulsion/engine[{i}]/alert/egt-exceedance", "out", "-", "0/1",
     "EGT above the limit in force (latched)"),
    ("propulsion/engine[{i}]/alert/autostart-fault", "out", "-", "0/1",
     "the autostart gave up"),
    ("propulsion/engine[{i}]/alert/fire", "out", "-", "0/1",
     "FIRE ENG: the nacelle's fire detection warns (dual-loop logic)"),
    ("propulsion/engine[{i}]/alert/fire-loop-fault", "out", "-", "0/1",
     "FIRE LOOP FAULT: a detector loop faulted (single-loop operation)"),
    ("propulsion/engine[{i}]/alert/oil-chip", "out", "-", "0/1",
     "debris on the magnetic chip detector"),
)
# the system outputs that change every frame (the rest change when the data bus samples them)
SYS_REVERSER = [t[0] for t in SYSTEM_OUTPUTS].index("propulsion/engine[{i}]/reverser-position-norm")
SYS_VALVE = [t[0] for t in SYSTEM_OUTPUTS].index("propulsion/engine[{i}]/start-valve-open")
N_SYS_SAMPLED = [t[0] for t in SYSTEM_OUTPUTS].index("propulsion/engine[{i}]/alert/eng-fail")
PNEUMATIC_INPUTS = (
    ("pneumatic/apu-bleed-cmd", "in", "-", "0/1", "APU bleed to the duct (default 1)"),
    ("pneumatic/ground-air-cmd", "in", "-", "0/1",
     "ground cart connected (effective only at rest on the ground; default 0)"),
    ("pneumatic/engine-bleed-cmd[{i}]", "in", "-", "0/1",
     "engine i's bleed to the duct: cross-bleed for the others' starts (default 1)"),
)
PNEUMATIC_DEFAULTS = {"pneumatic/apu-bleed-cmd": 1.0, "pneumatic/ground-air-cmd": 0.0,
                      "pneumatic/engine-bleed-cmd[{i}]": 1.0}
DUCT = ("pneumatic/duct-pressure-psig", "out", "psig", "0..100", "start-air duct pressure")
# what selects the EECs' approach idle (installation.toml [approach_idle]): JSBSim's own
APPROACH = (("fcs/flap-pos-deg", "in", "deg", "0..90",
             "trailing-edge flap position: at or beyond installation.toml [approach_idle] flaps_deg "
             "in the air, the EECs' approach idle"),
            ("gear/gear-pos-norm", "in/out", "-", "0..1",
             "landing gear position: down (1) in the air selects approach idle where "
             "[approach_idle] gear_down = 1; set at the start with the lever where "
             "[initial_condition.NAME] gear_down says"))
GROUND = ("gear/wow", "in", "-", "0/1",
          "JSBSim's weight on wheels (any gear unit), or a radio altitude (position/h-agl-ft less "
          "installation.toml [ground]) below 10 ft: on the ground (reverser interlock)")
AT_REST_FPS = 3.4             # ground speed below 2 kt: at rest (a ground cart can be connected)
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


def _c(t_degR: float) -> float:
    return t_degR / 1.8 - 273.15


def system_output_values(s) -> tuple:
    """The values of SYSTEM_OUTPUTS, in the table's order, from an InstalledOutputs."""
    oil, r, v, ind, a = s.oil, s.reverser, s.valve, s.indicated, s.alerts
    return (oil.pressure_psid, _c(oil.temperature_degR), oil.quantity_qt,
            0.0 if r is None else r.position_norm, v.valve_open_norm,
            ind.n1_pct, ind.n2_pct, _c(ind.egt_degR), ind.fuel_flow_pph, ind.oil_pressure_psid,
            _c(ind.oil_temperature_degR), ind.oil_quantity_qt, ind.vibration_n1,
            ind.vibration_n2, _c(ind.egt_max_degR)) + tuple(1.0 if x else 0.0 for x in a)


def engine_output_values(o, model_code: int) -> tuple:
    """The values of ENGINE_OUTPUTS, in the table's order, from an engine's common outputs (the
    bridge writes them, the CSV records them: a new output is added to both, here)."""
    wf = o.fuel_flow_pph
    return (o.n1_pct, o.n2_pct, o.thrust_lbf, wf / 3600.0, wf, o.egt_degR / 1.8 - 273.15,
            1.0 if o.phase_code == RUN else 0.0, float(o.phase_code), float(model_code))


FORCE = ("external_reactions/engine{i}/magnitude", "out", "lbf", "-20000..80000",
         "force applied by JSBSim at the engine location along its thrust axis")
FLIGHT_INPUTS = (
    ("atmosphere/P-psf", "in", "lbf/ft2", "-", "ambient static pressure"),
    ("atmosphere/T-R", "in", "degR", "-", "ambient static temperature"),
    ("velocities/mach", "in", "-", "0..3", "flight Mach number"),
    ("velocities/vt-fps", "in", "ft/s", "-", "true airspeed (ram drag)"),
)
TANK = ("propulsion/tank[{j}]/contents-lbs", "in/out", "lbm", "0..capacity",
        "feed-tank contents: each frame's burn is drawn from it; every tank set at the start where "
        "installation.toml [initial_condition.NAME] tank_contents_lbs says")
# what an initial condition needs that JSBSim's initialize files cannot carry (installation.toml
# [initial_condition.NAME]), written once after JSBSim has run the initial condition
INITIAL_LOADING = (
    ("gear/gear-cmd-norm", "out", "-", "0/1",
     "landing gear lever, set at the start where [initial_condition.NAME] gear_down says"),
    ("inertia/pointmass-weight-lbs[{k}]", "out", "lbs", "0..",
     "the aircraft's point masses (B747P: fuel beyond the tanks' capacity), set at the start where "
     "[initial_condition.NAME] pointmass_weight_lbs says"),
)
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
    ("ap/vs-limit-fps", "in", "ft/s", "0..100",
     "the altitude hold's largest climb or descent rate (default 25 ft/s)"),
)
# the flight controls each autopilot mode drives (aircraft/B747P/Systems/autopilot.xml)
AUTOPILOT_SURFACES = (("fcs/elevator-cmd-norm",), ("fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm"))
TRIM_PROPERTIES = ("ic/alpha-deg", "ic/gamma-deg", "fcs/pitch-trim-cmd-norm",
                   "accelerations/udot-ft_sec2", "accelerations/wdot-ft_sec2",
                   "accelerations/qdot-rad_sec2")
AIRCRAFT_OUTPUTS = ("velocities/vg-fps", "velocities/vc-kts", "position/h-sl-ft",
                    "attitude/psi-deg", "velocities/r-rad_sec", "inertia/weight-lbs")
# JSBSim's own values of the aircraft's motion (not plug-in properties: read, never written), for
# the objective tests (Motion)
MOTION_OUTPUTS = ("velocities/vc-kts", "velocities/vg-fps", "attitude/psi-deg", "attitude/phi-deg",
                  "aero/beta-deg", "position/distance-from-start-mag-mt",
                  "fcs/left-brake-cmd-norm", "fcs/right-brake-cmd-norm")
PLUGIN_PREFIXES = ("propulsion/engine[", "external_reactions/engine", "fcs/throttle-cmd-norm[",
                   "fcs/reverser-cmd-norm[", "ap/", "pneumatic/")


def icd_names(n_engines: int, n_tanks: int = 64) -> set[str]:
    """Every property name of the ICD for this many engines."""
    names = {p.format(i=i) for i in range(n_engines)
             for p, *_ in ENGINE_COMMANDS + ENGINE_OUTPUTS + SYSTEM_OUTPUTS + PNEUMATIC_INPUTS
             + (FORCE,)}
    names |= {p for p, *_ in FLIGHT_INPUTS + SIMULATION + AUTOPILOT + (DUCT,)}
    names |= {TANK[0].format(j=j) for j in range(n_tanks)}
    ids = [e.id for e in load_catalogue().entries]
    names |= {MALFUNCTION[0].format(i=i, id=m) for i in range(n_engines) for m in ids}
    names |= {MALFUNCTION_MASK[0].format(i=i) for i in range(n_engines)}
    return names


def unknown_plugin_properties(names, n_engines: int) -> list[str]:
    """Names that claim the plug-in's property space (engines, their forces and throttles) but
    are not in the ICD; JSBSim's own properties are not the bridge's business."""
    known = icd_names(n_engines)
    return sorted(n for n in set(names) if n.startswith(PLUGIN_PREFIXES) and n not in known)


class Motion(NamedTuple):
    """The aircraft's motion in one frame, as JSBSim has it (MOTION_OUTPUTS)."""
    t_s: float
    vc_kts: float
    vg_kts: float                 # ground speed
    psi_deg: float                # heading
    phi_deg: float                # bank
    beta_deg: float               # sideslip
    distance_ft: float            # horizontal distance from the initial position
    brake_norm: float             # the mean of the left and right brake commands


def _motion(t_s: float, nodes) -> Motion:
    vc, vg, psi, phi, beta, dist, lb, rb = (n.get_double_value() for n in nodes)
    return Motion(t_s, vc, vg * KT_PER_FT_S, psi, phi, beta, dist * FT_PER_M, 0.5 * (lb + rb))


class ScriptError(ConfigError):
    """A runscript JSBSim cannot fly as written: one line, exit status 2."""


@dataclass(frozen=True)
class ScriptInfo:
    aircraft: str
    properties: tuple[str, ...]      # every property name the script sets or tests
    end_s: float | None
    initialize: str | None = None    # the initial condition's name (<use initialize=...>)


def read_script(script: Path) -> ScriptInfo:
    """The aircraft a runscript uses, every property name it sets or tests, its end time."""
    try:
        root = ET.parse(script).getroot()
    except (ET.ParseError, OSError) as exc:
        raise ScriptError(f"{script}: not a readable JSBSim runscript ({exc})") from None
    use = root.find("use")
    if use is None or not use.get("aircraft"):
        raise ScriptError(f"{script}: no <use aircraft=...> element")
    names = [e.get("name") for e in root.iter("set") if e.get("name")]
    names += [e.text.strip() for e in root.iter("property") if e.text]
    for cond in root.iter("condition"):
        names += [tok for tok in (cond.text or "").split() if "/" in tok]
    run = root.find("run")
    try:
        end = float(run.get("end")) if run is not None and run.get("end") else None
    except ValueError:
        end = None
    return ScriptInfo(use.get("aircraft"), tuple(names), end, use.get("initialize"))


@contextmanager
def _jsbsim_output_captured(sink: list):
    """JSBSim's own console output (file descriptors 1 and 2) into sink[0] for the duration."""
    saved = [os.dup(1), os.dup(2)]
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        try:
            os.dup2(tmp.fileno(), 1)
            os.dup2(tmp.fileno(), 2)
            yield
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)
            tmp.seek(0)
            sink.append(tmp.read().decode(errors="replace"))


def _one_line(exc: Exception) -> str:
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    return lines[-1] if lines else type(exc).__name__


@dataclass
class EngineNodes:
    throttle: object
    cutoff: object
    starter: object
    ignition: object
    set_running: object
    autostart: object
    reverser: object
    fire_handle: object
    fire_bottles: object
    outputs: tuple
    force: object
    system_outputs: tuple
    bleed: object


SWITCH_NAMES = ("cutoff", "starter", "ignition", "set-running", "autostart")


class Bridge:
    """Reads the commands and the flight condition once per frame, writes every output once.
    warn(message) is told, once per property, of a command outside its range (then clamped)."""

    def __init__(self, fdm, feed_tanks: list[int], warn=None) -> None:
        pm = fdm.get_property_manager()

        def node(name: str):
            return pm.get_node(name, True)

        self.engines = []
        for i in range(len(feed_tanks)):
            cmds = [node(p.format(i=i)) for p, *_ in ENGINE_COMMANDS]
            self.engines.append(EngineNodes(
                *cmds, tuple(node(p.format(i=i)) for p, *_ in ENGINE_OUTPUTS),
                node(FORCE[0].format(i=i)),
                tuple(node(p.format(i=i)) for p, *_ in SYSTEM_OUTPUTS),
                node(PNEUMATIC_INPUTS[2][0].format(i=i))))
        for name, v in PNEUMATIC_DEFAULTS.items():
            for i in range(len(feed_tanks)):
                node(name.format(i=i)).set_double_value(v)
        # the malfunction properties: (engine, entry, node), read a slice per frame so that all
        # are read every MALFUNCTION_POLL_S; what each last said
        cat = load_catalogue()
        self.mf_nodes = tuple((i, e, node(MALFUNCTION[0].format(i=i, id=e.id)))
                              for i in range(len(feed_tanks)) for e in cat.entries)
        self.mf_seen = [0.0] * len(self.mf_nodes)
        self.mf_mask_nodes = tuple(node(MALFUNCTION_MASK[0].format(i=i))
                                   for i in range(len(feed_tanks)))
        self._mf_next = 0
        self._mf_index = {(i, e.id): k for k, (i, e, _) in enumerate(self.mf_nodes)}
        self.apu_bleed = node(PNEUMATIC_INPUTS[0][0])
        self.ground_air = node(PNEUMATIC_INPUTS[1][0])
        self.duct = node(DUCT[0])
        self.wow = None                      # JSBSim's own (after the model is loaded)
        self.flaps = self.gear = None        # likewise; what selects approach idle, if any
        self.approach_flaps_deg: float | None = None    # installation.toml [approach_idle]
        self.approach_gear_down = False
        # the height above the runway (position/h-agl-ft) below which the radio altitude reads
        # less than the installation's ground threshold (None: weight on wheels only)
        self.radio_ground_agl_ft: float | None = None
        self._sampled: list = [None] * len(feed_tanks)   # the indications last written
        self._alerts: list = [None] * len(feed_tanks)    # and the alerts
        self._written: list = [None] * len(feed_tanks)   # the systems' outputs last written
        self._vg = node("velocities/vg-fps")
        self.feed = sorted(set(feed_tanks))            # the tanks the engines burn from
        self.feed_nodes = tuple(node(TANK[0].format(j=j)) for j in self.feed)
        self.flight = tuple(node(p) for p, *_ in FLIGHT_INPUTS)
        self.trim_request = node(SIMULATION[0][0])
        self.ap: tuple = ()              # declared by the aircraft's autopilot system
        self._ap_engaged = [False, False]
        self._h = node("position/h-sl-ft")
        self._psi = node("attitude/psi-deg")
        self.trim_nodes = tuple(node(p) for p in TRIM_PROPERTIES)
        self.aircraft = tuple(node(p) for p in AIRCRAFT_OUTPUTS)
        self.motion_nodes = tuple(node(p) for p in MOTION_OUTPUTS)
        self._agl = node("position/h-agl-ft")
        self._pm = pm
        self.fdm = fdm
        self._error = Exception
        self.tanks: tuple = ()
        self.warn = warn
        self._warned: set[str] = set()

    @classmethod
    def load(cls, script: Path, root: Path, feed_tanks: list[int], info: ScriptInfo,
             warn=None) -> "Bridge":
        """JSBSim with its root at `root`, the bridge's properties created, the runscript loaded
        and its initial condition run. Whatever JSBSim refuses is one ScriptError line."""
        import sys
        import jsbsim
        sys.stdout.flush()
        sys.stderr.flush()
        os.environ.setdefault("JSBSIM_DEBUG", "0")    # no banner on stdout (the CSV may go there)
        fdm = jsbsim.FGFDMExec(str(root), None)
        fdm.set_debug_level(0)
        bridge = cls(fdm, feed_tanks, warn)
        said: list = []
        try:
            with _jsbsim_output_captured(said):
                ok = fdm.load_script(str(script)) and fdm.run_ic()
        except jsbsim.BaseError as exc:
            raise ScriptError(f"{script}: JSBSim refuses it: {_one_line(exc)}") from None
        if not ok:
            last = [ln.strip() for ln in said[0].splitlines() if ln.strip()] if said else []
            raise ScriptError(f"{script}: JSBSim could not load it"
                              + (f": {last[-1]}" if last else ""))
        bridge.after_load()
        missing = sorted({n for n in info.properties if not bridge._pm.hasNode(n)})
        if missing:
            raise ScriptError(f"{script}: property {missing[0]} is not defined (not by JSBSim, "
                              "the aircraft, the script nor the plug-in: docs/ICD.md)")
        bridge._error = jsbsim.BaseError
        return bridge

    def run(self) -> bool:
        """JSBSim's step; False when the runscript has ended."""
        try:
            return bool(self.fdm.run())
        except self._error as exc:
            raise ScriptError(f"JSBSim stopped at t = {self.sim_time():.3f} s: "
                              f"{_one_line(exc)}") from None

    def run_ic(self) -> None:
        self.fdm.run_ic()

    def sim_time(self) -> float:
        return self.fdm.get_sim_time()

    @property
    def dt_s(self) -> float:
        return self.fdm.get_delta_t()

    def trim_requested(self) -> bool:
        return self.trim_request.get_double_value() >= 0.5

    def h_agl_ft(self) -> float:
        return self._agl.get_double_value()

    def after_load(self) -> None:
        """The aircraft's tanks and autopilot properties, once the model is loaded."""
        names = [TANK[0].format(j=j) for j in range(64)]
        self.tanks = tuple(self._pm.get_node(n, False) for n in names if self._pm.hasNode(n))
        if self._pm.hasNode(GROUND[0]):
            self.wow = self._pm.get_node(GROUND[0], False)
        if self._pm.hasNode(APPROACH[0][0]):
            self.flaps = self._pm.get_node(APPROACH[0][0], False)
        if self._pm.hasNode(APPROACH[1][0]):
            self.gear = self._pm.get_node(APPROACH[1][0], False)
        if all(self._pm.hasNode(p) for p, *_ in AUTOPILOT):
            self.ap = tuple(self._pm.get_node(p, False) for p, *_ in AUTOPILOT)
            self.ap_surfaces = tuple(tuple(self._pm.get_node(p, True) for p in names)
                                     for names in AUTOPILOT_SURFACES)

    # ------------------------------------------------------------- reads
    def fuel_total_lbs(self) -> float:
        return sum(n.get_double_value() for n in self.tanks)

    def feed_contents(self) -> list[float]:
        """Contents (lbm) of the feed tanks, in the order of self.feed."""
        return [n.get_double_value() for n in self.feed_nodes]

    def ambient(self) -> Ambient:
        """Ambient pressure (psia), temperature (degR), Mach, true airspeed (ft/s)."""
        p, t, m, v = (n.get_double_value() for n in self.flight)
        return Ambient(p / 144.0, t, m, v)

    def _out_of_range(self, i: int, what: str, v: float, used: float) -> None:
        name = (ENGINE_COMMANDS[0][0] if what == "throttle" else
                ENGINE_COMMANDS[6][0] if what == "reverser" else
                ENGINE_COMMANDS[8][0] if what == "bottles" else
                ENGINE_COMMANDS[7][0] if what == "fire-handle" else
                ENGINE_COMMANDS[1 + SWITCH_NAMES.index(what)][0]).format(i=i)
        if self.warn is not None and name not in self._warned:
            self._warned.add(name)
            rng = "0..1" if what in ("throttle", "reverser") else \
                "0, 1 or 2" if what == "bottles" else "0 or 1"
            self.warn(f"{name} = {v:g} is outside {rng}; used as {used:g}")

    def controls(self, i: int) -> Controls:
        e = self.engines[i]
        thr = e.throttle.get_double_value()
        if not 0.0 <= thr <= 1.0:
            used = min(max(thr, 0.0), 1.0) if thr == thr else 0.0
            self._out_of_range(i, "throttle", thr, used)
            thr = used
        rv = e.reverser.get_double_value()
        if not 0.0 <= rv <= 1.0:
            used = min(max(rv, 0.0), 1.0) if rv == rv else 0.0
            self._out_of_range(i, "reverser", rv, used)
            rv = used
        fb = e.fire_bottles.get_double_value()
        if fb != 0.0:
            used = min(max(round(fb), 0), 2) if fb == fb else 0
            if used != fb:
                self._out_of_range(i, "bottles", fb, used)
            fb = used
        return Controls(thr, self._switch(i, "cutoff", e.cutoff),
                        self._switch(i, "starter", e.starter),
                        self._switch(i, "ignition", e.ignition), rv,
                        self._switch(i, "autostart", e.autostart),
                        self._switch(i, "fire-handle", e.fire_handle), int(fb))

    def malfunction_commands(self, dt_s: float) -> list[Command]:
        """The malfunction properties that changed since last read (a slice of them each frame:
        all of them every MALFUNCTION_POLL_S), as the bus's commands (source: runscript)."""
        nodes = self.mf_nodes
        per = max(1, math.ceil(len(nodes) * dt_s / MALFUNCTION_POLL_S))
        k0 = self._mf_next
        out = []
        for k in range(k0, min(k0 + per, len(nodes))):
            v = nodes[k][2].get_double_value()
            if v != self.mf_seen[k]:
                self.mf_seen[k] = v
                i, e, _ = nodes[k]
                out.append(Command("insert" if v != 0.0 else "clear", i, e.id, v, 0.0, 0.0,
                                   "runscript"))
        self._mf_next = 0 if k0 + per >= len(nodes) else k0 + per
        return out

    def mark_malfunction_refused(self, cmd: Command) -> None:
        """A property value the bus refused: written back to what is active (0)."""
        k = self._mf_index[(cmd.engine, cmd.id)]
        self.mf_nodes[k][2].set_double_value(0.0)
        self.mf_seen[k] = 0.0

    def write_malfunctions(self, active: list[dict], masks: list[int]) -> None:
        """What the bus has active, after a change (an entry that ended by itself, or a clear
        from another source, shows as 0): active[i] = {id: value}."""
        for k, (i, e, n) in enumerate(self.mf_nodes):
            v = active[i].get(e.id, 0.0)
            if v != self.mf_seen[k]:
                n.set_double_value(v)
                self.mf_seen[k] = v
        for n, m in zip(self.mf_mask_nodes, masks):
            n.set_double_value(float(m))

    def side(self) -> AircraftSide:
        """On the ground (any gear unit's weight on wheels), at rest, the pneumatic sources,
        and whether the landing configuration (flaps, gear) asks approach idle."""
        on_ground = (self.wow is not None and self.wow.get_double_value() >= 0.5) or (
            self.radio_ground_agl_ft is not None
            and self._agl.get_double_value() < self.radio_ground_agl_ft)
        approach = (self.approach_flaps_deg is not None and self.flaps is not None
                    and self.flaps.get_double_value() >= self.approach_flaps_deg) or (
            self.approach_gear_down and self.gear is not None
            and self.gear.get_double_value() >= 0.99)
        return AircraftSide(on_ground, on_ground and self._vg.get_double_value() < AT_REST_FPS,
                            self.apu_bleed.get_double_value() >= 0.5,
                            self.ground_air.get_double_value() >= 0.5,
                            tuple(e.bleed.get_double_value() >= 0.5 for e in self.engines),
                            approach)

    def _switch(self, i: int, what: str, node) -> bool:
        v = node.get_double_value()
        if v != 0.0 and v != 1.0:
            self._out_of_range(i, what, v, 1.0 if v >= 0.5 else 0.0)
        return v >= 0.5

    def all_controls(self) -> list[Controls]:
        return [self.controls(i) for i in range(len(self.engines))]

    def set_running(self, i: int) -> bool:
        return self._switch(i, "set-running", self.engines[i].set_running)

    def ap_modes(self) -> tuple[float, float]:
        if not self.ap:
            return 0.0, 0.0
        return self.ap[0].get_double_value(), self.ap[1].get_double_value()

    def aircraft_state(self) -> tuple[float, ...]:
        return tuple(n.get_double_value() for n in self.aircraft)

    def motion(self) -> Motion:
        """Speeds, attitude, sideslip, distance from the start and brakes, this frame."""
        return _motion(self.sim_time(), self.motion_nodes)

    # ------------------------------------------------------------- writes
    def write(self, outs, codes, forces_lbf, systems=None, duct_psig: float = 0.0) -> None:
        """Every engine output, its systems' outputs and force, once."""
        for e, o, m, f in zip(self.engines, outs, codes, forces_lbf):
            for n, v in zip(e.outputs, engine_output_values(o, m)):
                n.set_double_value(v)
            e.force.set_double_value(f)
        if systems is not None:
            for k, (e, s) in enumerate(zip(self.engines, systems)):
                if s.indicated is not self._sampled[k]:     # sampled anew (plugin/installed.py)
                    self._sampled[k] = s.indicated
                    nodes, values = e.system_outputs, system_output_values(s)
                    for j in range(N_SYS_SAMPLED):
                        nodes[j].set_double_value(values[j])
                    if s.alerts != self._alerts[k]:         # the alerts as they change
                        self._alerts[k] = s.alerts
                        for j in range(N_SYS_SAMPLED, len(nodes)):
                            nodes[j].set_double_value(values[j])
                elif s is not self._written[k]:             # the per-frame ones only
                    e.system_outputs[SYS_REVERSER].set_double_value(
                        0.0 if s.reverser is None else s.reverser.position_norm)
                    e.system_outputs[SYS_VALVE].set_double_value(s.valve.valve_open_norm)
                self._written[k] = s
            self.duct.set_double_value(duct_psig)

    def set_feed_contents(self, lbm: list[float]) -> None:
        for n, v in zip(self.feed_nodes, lbm):
            n.set_double_value(v)

    def latch_autopilot(self) -> tuple[float, float]:
        """On engagement, a setpoint of 0 takes the current altitude or heading. Returns the
        modes (as ap_modes())."""
        if not self.ap:
            return 0.0, 0.0
        alt_hold, hdg_hold, alt_set, hdg_set = self.ap[:4]
        modes = (alt_hold.get_double_value(), hdg_hold.get_double_value())
        for k, (v, setp, now) in enumerate(((modes[0], alt_set, self._h),
                                            (modes[1], hdg_set, self._psi))):
            on = v >= 0.5
            if on and not self._ap_engaged[k] and setp.get_double_value() == 0.0:
                setp.set_double_value(now.get_double_value())
            self._ap_engaged[k] = on
        return modes

    @contextmanager
    def autopilot_held_off(self):
        """The autopilot disengaged for the duration (the trim's evaluations), then engaged
        again as it was. The surfaces an engaged mode drives start from neutral: the mode
        takes them over at its first frame."""
        if not self.ap:
            yield
            return
        was = [n.get_double_value() for n in self.ap[:2]]
        for k, n in enumerate(self.ap[:2]):
            if was[k] >= 0.5:
                for surf in self.ap_surfaces[k]:
                    surf.set_double_value(0.0)
            n.set_double_value(0.0)
        try:
            yield
        finally:
            for n, v in zip(self.ap[:2], was):
                n.set_double_value(v)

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

    def set_initial_loading(self, where: str, gear_down: bool | None,
                            tank_contents_lbs: tuple[float, ...] | None,
                            pointmass_weight_lbs: tuple[float, ...] | None) -> None:
        """What an initial condition needs that its JSBSim file cannot carry: the gear (lever and
        position), every tank's contents, the point masses' weights (None: as the aircraft file
        has them); then JSBSim's initial condition is run again with them. `where` names the
        source in a refusal (ScriptError)."""
        pm = self._pm
        if gear_down is not None:
            v = 1.0 if gear_down else 0.0
            pm.get_node(INITIAL_LOADING[0][0], True).set_double_value(v)
            pm.get_node(APPROACH[1][0], True).set_double_value(v)
        if tank_contents_lbs is not None:
            if len(tank_contents_lbs) != len(self.tanks):
                raise ScriptError(f"{where}: tank_contents_lbs has {len(tank_contents_lbs)} "
                                  f"values, the aircraft {len(self.tanks)} tanks")
            for j, (n, v) in enumerate(zip(self.tanks, tank_contents_lbs)):
                n.set_double_value(v)
                if n.get_double_value() < v - 1e-6:       # JSBSim holds a tank to its capacity
                    raise ScriptError(f"{where}: tank {j} holds at most "
                                      f"{n.get_double_value():.1f} lb, not {v:g}")
        if pointmass_weight_lbs is not None:
            name = INITIAL_LOADING[1][0]
            have = 0
            while pm.hasNode(name.format(k=have)):
                have += 1
            if len(pointmass_weight_lbs) > have:
                raise ScriptError(f"{where}: pointmass_weight_lbs has {len(pointmass_weight_lbs)} "
                                  f"values, the aircraft {have} point masses")
            for k, v in enumerate(pointmass_weight_lbs):
                pm.get_node(name.format(k=k), False).set_double_value(v)
        self.fdm.run_ic()


def stock_b747(throttle_norm: float = 1.0):
    """The jsbsim package's own B747 (its four built-in table engines) on the runway at reset00,
    engines running at the throttle: the yardstick of bench, a peer in the tests."""
    import jsbsim
    os.environ.setdefault("JSBSIM_DEBUG", "0")
    fdm = jsbsim.FGFDMExec(None, None)
    fdm.set_debug_level(0)
    if not (fdm.load_model("B747") and fdm.load_ic("reset00", True) and fdm.run_ic()):
        raise ScriptError("the jsbsim package's B747 could not be loaded")
    fdm["propulsion/set-running"] = -1
    for i in range(4):
        fdm[f"fcs/throttle-cmd-norm[{i}]"] = throttle_norm
    return fdm


# The plug-in's engine commands a runscript may set, in the stock B747's own properties: FGTurbine
# has no per-engine cutoff or starter property, FGPropulsion applies propulsion/cutoff_cmd and
# propulsion/starter_cmd to propulsion/active_engine (-1: all engines), so each becomes three sets:
# select the engine, command it, select all again.
_STOCK_ENGINE_SETS = {
    "cutoff-cmd": "propulsion/cutoff_cmd",
    "starter-cmd": "propulsion/starter_cmd",
}
_STOCK_ACTIVE_ENGINE = "propulsion/active_engine"
_ENGINE_PROPERTY = re.compile(r"propulsion/engine\[(\d+)\]/([a-z-]+)$")


_TRAILING_NUMBER = re.compile(r"-?\d+(\.\d*)?\s*$")


def _event_condition(script: Path, root, name: str):
    ev = next((e for e in root.iter("event") if e.get("name") == name), None)
    cond = ev.find("condition") if ev is not None else None
    if cond is None or not _TRAILING_NUMBER.search(cond.text or ""):
        raise ScriptError(f"{script}: no event {name!r} whose condition ends with a number")
    return cond


def event_trigger(script: Path, name: str) -> float:
    """The number the condition of the runscript's event `name` compares with (its trigger)."""
    cond = _event_condition(script, _parse(script).getroot(), name)
    return float(_TRAILING_NUMBER.search(cond.text).group(0))


def runscript_variant(script: Path, dest: Path, *, triggers: dict[str, float] | None = None,
                      end_s: float | None = None) -> Path:
    """A copy of a runscript at dest: the events named in triggers fire at another value (the
    number their condition compares with), the run ends at end_s. The same scenario, varied."""
    tree = _parse(script)
    root = tree.getroot()
    for name, value in (triggers or {}).items():
        cond = _event_condition(script, root, name)
        cond.text = _TRAILING_NUMBER.sub(f"{value:g}", cond.text.strip())
    if end_s is not None:
        root.find("run").set("end", f"{end_s:g}")
    tree.write(dest)
    return dest


def _parse(script: Path) -> ET.ElementTree:
    try:
        return ET.parse(script)
    except (ET.ParseError, OSError) as exc:
        raise ScriptError(f"{script}: not a readable JSBSim runscript ({exc})") from None


def stock_b747_script(script: Path, dest: Path) -> Path:
    """A runscript of the plug-in's B747P rewritten for the jsbsim package's own B747 with its
    four table engines: the same initial condition and events, the plug-in's engine commands in
    JSBSim's own properties (set-running is JSBSim's too; cutoff and starter through
    propulsion/active_engine), the autopilot's sets dropped (the stock B747 has no autopilot).
    Anything else of the plug-in's interface is refused."""
    tree = _parse(script)
    root = tree.getroot()
    use = root.find("use")
    if use is None or use.get("aircraft") != "B747P":
        raise ScriptError(f"{script}: not a B747P runscript")
    use.set("aircraft", "B747")
    ap = {p for p, *_ in AUTOPILOT}
    for parent in list(root.iter()):
        for k, s in reversed(list(enumerate(parent))):
            if s.tag != "set":
                continue
            name = s.get("name", "")
            m = _ENGINE_PROPERTY.match(name)
            if name in ap:
                parent.remove(s)
            elif m and m[2] in _STOCK_ENGINE_SETS:
                parent.remove(s)
                for j, (prop, value) in enumerate(((_STOCK_ACTIVE_ENGINE, m[1]),
                                                   (_STOCK_ENGINE_SETS[m[2]], s.get("value")),
                                                   (_STOCK_ACTIVE_ENGINE, "-1"))):
                    parent.insert(k + j, ET.Element("set", name=prop, value=value))
            elif m and m[2] != "set-running" or name.startswith(FORCE[0].split("{")[0]) \
                    or name in {p for p, *_ in SIMULATION}:
                raise ScriptError(f"{script}: {name} has no equivalent on the stock B747")
    tree.write(dest)
    return dest


class StockFrame(NamedTuple):
    """One frame of the stock B747: its motion and its four engines."""
    motion: Motion
    thrust_lbf: tuple[float, ...]
    n2_pct: tuple[float, ...]
    running: tuple[bool, ...]
    throttle_norm: tuple[float, ...]


def fly_stock_b747(script: Path, stop: Callable[[Motion], bool] | None = None,
                   every: int = 1) -> list[StockFrame]:
    """A B747P runscript flown by the jsbsim package's own B747 (stock_b747_script): every
    `every`-th frame, from the initial condition until the script ends or stop(motion) is
    true. The peer of the objective tests."""
    import jsbsim
    os.environ.setdefault("JSBSIM_DEBUG", "0")
    with tempfile.TemporaryDirectory() as tmp:
        peer = stock_b747_script(Path(script), Path(tmp) / Path(script).name)
        fdm = jsbsim.FGFDMExec(None, None)
        fdm.set_debug_level(0)
        said: list = []
        with _jsbsim_output_captured(said):
            ok = fdm.load_script(str(peer)) and fdm.run_ic()
        if not ok:
            raise ScriptError(f"{script}: the stock B747 could not fly it")
    pm = fdm.get_property_manager()
    motion = tuple(pm.get_node(p, False) for p in MOTION_OUTPUTS)
    n = fdm.get_propulsion().get_num_engines()
    eng = tuple(tuple(pm.get_node(p.format(i=i), False) for i in range(n))
                for p in ("propulsion/engine[{i}]/thrust-lbs", "propulsion/engine[{i}]/n2",
                          "propulsion/engine[{i}]/set-running", "fcs/throttle-cmd-norm[{i}]"))
    out: list[StockFrame] = []
    k = 0
    while True:
        m = _motion(fdm.get_sim_time(), motion)
        if k % every == 0:
            out.append(StockFrame(m, *(tuple(x.get_double_value() for x in nodes)
                                       for nodes in eng[:2]),
                                  tuple(x.get_double_value() >= 0.5 for x in eng[2]),
                                  tuple(x.get_double_value() for x in eng[3])))
        if stop is not None and stop(m):
            break
        k += 1
        if not fdm.run():
            break
    return out
