"""The systems around each installed engine (DESIGN.md, systems/): start air and the starter, the
thrust reverser, the oil system, and the cockpit indications and alerts. Each module is a pure
`initial_state` / `step` pair on immutable parameters loaded from the engine's folder, like the
engine models; `plugin/installed.py` wires them around an engine model in the frame's order."""
