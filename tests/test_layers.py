"""The package's layers: every import in src/ goes down (or sideways without a cycle), never up."""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "pushgraspthrow"

#: Lowest first. A module may import its own part and anything in a lower layer.
LAYERS = (
    {"errors"},
    {"files", "threads", "provenance", "paper", "weights", "cluster"},
    {"sim"},
    {"perception"},
    {"grasping"},
    {"throwing", "pushing", "scenes", "viz"},
    {"perturb"},
    {"envs"},
    {"policies"},
    {"rl"},
    {"eval"},
    {"pipeline", "report"},
    {"cli"},
)
LAYER = {part: i for i, parts in enumerate(LAYERS) for part in parts}


def _part(module: str) -> str | None:
    """``pushgraspthrow.sim.cell`` -> ``sim``; the package root (it only registers the envs) -> None."""
    names = module.split(".")
    return names[1] if names[0] == "pushgraspthrow" and len(names) > 1 else None


def _here(path: Path) -> str | None:
    parts = [p for p in path.relative_to(SRC).with_suffix("").parts if p != "__init__"]
    return _part(".".join(["pushgraspthrow", *parts]))


def _imports(path: Path) -> set[str]:
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            found.add(node.module)
        elif isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
    return {m for m in found if m.startswith("pushgraspthrow")}


def test_every_part_has_a_layer() -> None:
    parts = {
        p.stem if p.is_file() else p.name for p in SRC.iterdir() if p.suffix == ".py" or (p / "__init__.py").is_file()
    }
    assert parts - {"__init__"} == set(LAYER)


def _cross_imports() -> list[tuple[str, str, str]]:
    """(file, imported module, its part) for every import of another part of the package."""
    found = []
    for path in SRC.rglob("*.py"):
        here = _here(path)
        for module in _imports(path):
            there = _part(module)
            if here and there and there != here:
                found.append((here, there, f"{path.relative_to(SRC)} imports {module}"))
    return found


def test_no_import_goes_up_a_layer() -> None:
    upward = [line for here, there, line in _cross_imports() if LAYER[there] > LAYER[here]]
    assert not upward, upward


def test_parts_of_one_layer_do_not_import_each_other() -> None:
    sideways = [line for here, there, line in _cross_imports() if LAYER[there] == LAYER[here]]
    assert not sideways, sideways


def _module(path: Path) -> str:
    parts = [p for p in path.relative_to(SRC).with_suffix("").parts if p != "__init__"]
    return ".".join(["pushgraspthrow", *parts])


def test_no_module_imports_itself_round_a_cycle() -> None:
    """Within a part too: every import (lazy ones and type-only ones included) of one module by
    another leaves the import graph without a cycle."""
    modules = {_module(p): p for p in SRC.rglob("*.py")}
    graph = {m: {i for i in _imports(p) if i in modules and i != m} for m, p in modules.items()}
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def walk(module: str, path: list[str]) -> list[str] | None:
        state[module] = 1
        for nxt in sorted(graph[module]):
            if state.get(nxt) == 1:
                return [*path, module, nxt]
            if nxt not in state and (cycle := walk(nxt, [*path, module])):
                return cycle
        state[module] = 2
        return None

    for module in sorted(graph):
        if module not in state:
            cycle = walk(module, [])
            assert cycle is None, " -> ".join(cycle)


def test_envs_hold_only_envs() -> None:
    """``envs/`` defines the MDPs (their configuration and shared action contract); no policy lives there."""
    names = {p.stem for p in (SRC / "envs").glob("*.py")} - {"__init__"}
    assert names == {"actions", "config", "push_grasp", "push_grasp_throw", "throw"}
