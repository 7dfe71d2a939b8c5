"""Imports flow one way: no cycle in the graph of ALL import statements of
``autopilot/`` (module level, inside functions, under TYPE_CHECKING), and no module
imports one from a layer above its own."""

import ast
from pathlib import Path

import pytest

PKG = Path(__file__).resolve().parents[2] / "autopilot"

#: the layers, bottom up: a module may import its own layer and those below.  The
#: first matching prefix decides (a module's dotted name under ``autopilot``).
LAYERS = [
    ("core", ("core",)),
    ("aircraft", ("aircraft",)),
    ("model", ("model",)),
    ("plant", ("plant",)),
    ("sensors", ("sensors",)),
    ("estimation", ("estimation",)),
    ("guidance", ("guidance",)),
    ("control", ("control",)),
    ("mission", ("mission",)),
    ("record", ("record",)),
    ("analysis", ("analysis",)),
    ("plots", ("plots",)),
    ("flight", ("flight",)),
    ("apps", ("apps", "__main__")),
]


def _modules():
    mods = {}
    for p in PKG.rglob("*.py"):
        parts = list(p.relative_to(PKG.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        mods[".".join(parts)] = p
    return mods


def _resolve(name, mods):
    """The module an import names: itself, or the nearest package that exists."""
    while name not in mods and "." in name:
        name = name.rsplit(".", 1)[0]
    return name if name in mods else None


def import_graph():
    """Module -> the set of project modules its import statements name (every one)."""
    mods = _modules()
    graph = {m: set() for m in mods}
    for m, p in mods.items():
        here = m.split(".") if p.name == "__init__.py" else m.split(".")[:-1]
        for node in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    base = ".".join(here[:len(here) - node.level + 1] + ([base] if base else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base
                           for a in node.names]
            for t in targets:
                if t.startswith("autopilot"):
                    r = _resolve(t, mods)
                    if r is not None and r != m:
                        graph[m].add(r)
    return graph


def find_cycle(graph):
    """One import cycle as a list of modules, or None."""
    state, stack = {}, []

    def visit(v):
        state[v] = 1
        stack.append(v)
        for w in sorted(graph[v]):
            if state.get(w) == 1:
                return stack[stack.index(w):] + [w]
            if w not in state:
                found = visit(w)
                if found:
                    return found
        stack.pop()
        state[v] = 2
        return None

    for v in sorted(graph):
        if v not in state:
            found = visit(v)
            if found:
                return found
    return None


def layer_of(module: str) -> int:
    """The index in LAYERS of a module (``autopilot.x.y``); len(LAYERS) if none.

    The package root holds only the version: it is shared.
    """
    if module == "autopilot":
        return 0
    head = module.split(".")[1]
    for k, (_, prefixes) in enumerate(LAYERS):
        if head in prefixes:
            return k
    return len(LAYERS)


def test_no_import_cycle_anywhere_in_the_package():
    assert find_cycle(import_graph()) is None, " -> ".join(find_cycle(import_graph()))


def test_imports_go_down_the_layers_only():
    bad = [f"{m} ({LAYERS[layer_of(m)][0]}) imports {t} ({LAYERS[layer_of(t)][0]})"
           for m, ts in import_graph().items() for t in ts if layer_of(t) > layer_of(m)]
    assert not bad, "\n".join(bad)


def test_every_module_has_a_layer():
    assert [m for m in import_graph() if layer_of(m) == len(LAYERS)] == []


@pytest.mark.parametrize("code, cycle", [
    # a function-level import hides a circle; it does not remove it
    ({"a": "import autopilot.b\n", "b": "def f():\n    from autopilot import a\n"}, True),
    ({"a": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from autopilot.b import X\n",
      "b": "from autopilot.a import Y\n"}, True),
    ({"a": "import autopilot.b\n", "b": "import os\n"}, False),
])
def test_the_cycle_finder_sees_hidden_imports(tmp_path, monkeypatch, code, cycle):
    pkg = tmp_path / "autopilot"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    for name, text in code.items():
        (pkg / f"{name}.py").write_text(text)
    monkeypatch.setattr(__import__(__name__), "PKG", pkg)
    assert (find_cycle(import_graph()) is not None) == cycle


# -- the stages talk through autopilot.core.contracts -----------------------------------

#: the stage packages: each imports core (its contracts), the layers below and, where
#: listed in CROSS_STAGE, another stage's module
STAGES = ("plant", "sensors", "estimation", "control", "mission")
#: (a stage, a module of another stage it imports): configuration and helpers, never a
#: message (those are in autopilot.core.contracts)
CROSS_STAGE = {
    ("sensors", "autopilot.plant"), ("sensors", "autopilot.plant.truth"),
    ("estimation", "autopilot.sensors.config"), ("estimation", "autopilot.sensors.truth"),
    ("control", "autopilot.plant"), ("control", "autopilot.estimation.wind"),
    # the offset-free model's derivative offset and gamma, and the guard INL-MPC
    # builds when it is given none (used on its own)
    ("control", "autopilot.estimation.disturbance"), ("control", "autopilot.estimation.guard"),
    ("mission", "autopilot.control.mpc.settings"), ("mission", "autopilot.sensors.config"),
    ("mission", "autopilot.sensors.faults"), ("mission", "autopilot.estimation.wind"),
}
#: the messages between the stages, defined once in autopilot.core.contracts
MESSAGES = ("Target", "Estimate", "CheckedEstimate", "StepDiagnostics")


def _package(module: str) -> str:
    return module.split(".")[1] if "." in module else ""


def cross_stage_imports(graph):
    """The imports of a stage package from another stage package not in CROSS_STAGE."""
    return sorted(f"{m} imports {t}" for m, ts in graph.items() if _package(m) in STAGES
                  for t in ts if _package(t) in STAGES and _package(t) != _package(m)
                  and (_package(m), t) not in CROSS_STAGE)


def message_imports_elsewhere(pkg: Path):
    """``from X import <message>`` anywhere in the package with X not the contracts."""
    bad = []
    for p in sorted(pkg.rglob("*.py")):
        for node in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            inside = p.parent.name == "contracts" and p.parent.parent.name == "core"
            if isinstance(node, ast.ImportFrom) and node.module != "autopilot.core.contracts" \
                    and not inside:
                bad += [f"{p.relative_to(pkg.parent)}: {a.name} from {node.module}"
                        for a in node.names if a.name in MESSAGES]
    return bad


def test_the_stage_packages_import_only_core_and_the_layers_below():
    assert cross_stage_imports(import_graph()) == []


def test_the_messages_are_imported_from_the_contracts_only():
    assert message_imports_elsewhere(PKG) == []


def test_the_stage_and_message_checks_see_a_stage_reaching_into_another(tmp_path,
                                                                       monkeypatch):
    pkg = tmp_path / "autopilot"
    for d in ("core", "control", "mission"):
        (pkg / d).mkdir(parents=True)
        (pkg / d / "__init__.py").write_text("")
    (pkg / "__init__.py").write_text("")
    (pkg / "core" / "contracts.py").write_text("class Target: ...\n")
    (pkg / "control" / "mpc.py").write_text("from autopilot.core.contracts import Target\n")
    (pkg / "mission" / "legs.py").write_text("from autopilot.control.mpc import Target\n")
    monkeypatch.setattr(__import__(__name__), "PKG", pkg)
    assert cross_stage_imports(import_graph()) == [
        "autopilot.mission.legs imports autopilot.control.mpc"]
    assert message_imports_elsewhere(pkg) == ["autopilot/mission/legs.py: Target from "
                                              "autopilot.control.mpc"]


# -- the flight asks no stage what it has ------------------------------------------------

def probes(source: str, name: str = "<snippet>"):
    """The ``getattr``/``hasattr`` calls in Python source: ``name:line: call``."""
    return [f"{name}:{node.lineno}: {node.func.id}" for node in ast.walk(ast.parse(source))
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
            and node.func.id in ("getattr", "hasattr")]


def test_the_flight_calls_only_what_the_contracts_name():
    found = [hit for p in sorted((PKG / "flight").glob("*.py"))
             for hit in probes(p.read_text(encoding="utf-8"), p.name)]
    assert found == []


def test_the_probe_check_sees_a_probe():
    snippet = ("def start(self, ctl):\n"
               "    if hasattr(ctl, 'prepare'):\n"
               "        ctl.prepare()\n"
               "    return getattr(ctl, 'wind_ne_mps', None)\n")
    assert probes(snippet) == ["<snippet>:2: hasattr", "<snippet>:4: getattr"]
    assert probes("def start(self, ctl):\n    ctl.prepare()\n") == []
