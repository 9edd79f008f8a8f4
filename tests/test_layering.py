"""Imports go one way (DESIGN.md): no cycles among the package's modules; the component library
and the controls never import the transfer-function package, a command, the bridge, the frame or
the propulsion; only the adapters touch the outside world (jsbsim, rerun, pymavlink)."""

from __future__ import annotations

import ast
from pathlib import Path

from conftest import ROOT


PKG = ROOT / "plugin"
ADAPTERS = {"plugin.bridge", "plugin.telemetry", "plugin.instructor", "plugin.cli.view"}
OUTSIDE = ("jsbsim", "rerun", "pymavlink")
LOW_LAYERS = ("plugin.cycle", "plugin.control")
NOT_BELOW = ("plugin.tf", "plugin.cli", "plugin.bridge", "plugin.propulsion", "plugin.app",
             "plugin.installed", "plugin.telemetry", "plugin.instructor", "plugin.__main__")


def module_name(path: Path, root: Path = ROOT) -> str:
    rel = path.relative_to(root).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def imports(path: Path, root: Path = ROOT) -> set[str]:
    """Every module a file imports, at module level or inside functions, absolute names."""
    name = module_name(path, root)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out.add(mod)
            for a in node.names:                    # from . import x: x may be a module
                out.add(f"{mod}.{a.name}")
    return out


def graph() -> dict[str, set[str]]:
    files = {module_name(p): p for p in PKG.rglob("*.py")}
    return {m: {i for i in imports(p) if i in files} - {m} for m, p in files.items()}


def test_no_import_cycles():
    g = graph()
    state: dict[str, int] = {}
    cycles = []

    def visit(m, stack):
        state[m] = 1
        stack.append(m)
        for n in sorted(g[m]):
            if state.get(n) == 1:
                cycles.append(stack[stack.index(n):] + [n])
            elif n not in state:
                visit(n, stack)
        stack.pop()
        state[m] = 2

    for m in sorted(g):
        if m not in state:
            visit(m, [])
    assert not cycles, "import cycles:\n" + "\n".join(" -> ".join(c) for c in cycles)


def test_component_library_and_controls_stay_below():
    bad = []
    for p in PKG.rglob("*.py"):
        m = module_name(p)
        if m.startswith(LOW_LAYERS):
            bad += [f"{m} imports {i}" for i in sorted(imports(p))
                    if i.startswith(NOT_BELOW) or i.split(".")[0] in OUTSIDE]
    assert not bad, "\n".join(bad)


def test_only_the_adapters_touch_the_outside_world():
    bad = []
    for p in PKG.rglob("*.py"):
        m = module_name(p)
        if m not in ADAPTERS:
            bad += [f"{m} imports {i}" for i in sorted(imports(p)) if i.split(".")[0] in OUTSIDE]
    assert not bad, "\n".join(bad)


def test_the_check_sees_a_violation(tmp_path):
    """The import reader itself: a relative import from cycle/ into tf/ is seen as plugin.tf."""
    f = tmp_path / "plugin" / "cycle" / "probe.py"
    f.parent.mkdir(parents=True)
    f.write_text("from ..tf import model\nimport jsbsim\n")
    found = imports(f, tmp_path)
    assert "plugin.tf.model" in found and "jsbsim" in found
