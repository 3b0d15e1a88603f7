"""Scenarios: which objects lie where, which one is the target, and where the basket stands.

A scenario is plain data (dataclasses) that can be sampled from a seeded generator, saved to and
loaded from a JSON file, and built into a MuJoCo model by :mod:`pushgraspthrow.sim.cell`.

JSON format (version 1)::

    {
      "format": "pushgraspthrow-scenario",
      "version": 1,
      "name": "cubic-0",                      # optional, free text
      "target": "target",                     # name of one of the objects
      "objects": [
        {"name": "target", "shape": "box",    # box | cylinder | sphere
         "size": [0.025, 0.025, 0.025],       # MuJoCo half-sizes [m]: box (hx, hy, hz),
                                              #   cylinder (radius, half-height), sphere (radius)
         "mass": 0.08,                        # kg, > 0
         "friction": 0.7,                     # sliding friction coefficient, > 0
         "rgba": [0.1, 0.8, 0.1, 1.0],        # colour, each in [0, 1]
         "pos": [0.45, 0.0, 0.025],           # centre [m], world frame (table top is z = 0)
         "quat": [1, 0, 0, 0]},               # optional orientation (w, x, y, z), default upright
        ...
      ],
      "basket": {"pos": [0.3, -0.5],          # optional; centre on the table [m]
                 "yaw": 0.0,                  # optional, rad
                 "half_size": 0.15,           # optional, inner half width [m]
                 "height": 0.15}              # optional, wall height [m]
    }

Malformed input raises :class:`~pushgraspthrow.errors.ScenarioError` naming the field (for
example ``objects[2].size``) and what would be valid.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from pushgraspthrow.errors import ScenarioError
from pushgraspthrow.files import read_json
from pushgraspthrow.sim.layout import UR5E_REACH, WORKSPACE, in_workspace

FORMAT = "pushgraspthrow-scenario"
VERSION = 1
SHAPE_SIZES = {"box": 3, "cylinder": 2, "sphere": 1}
TARGET_RGBA = (0.1, 0.75, 0.2, 1.0)  # the target is found by colour: green, as in the paper
DISTRACTOR_RGBAS = (
    (0.85, 0.15, 0.15, 1.0),
    (0.15, 0.3, 0.85, 1.0),
    (0.9, 0.8, 0.1, 1.0),
    (0.9, 0.5, 0.1, 1.0),
    (0.6, 0.2, 0.7, 1.0),
)
CUBE_HALF = 0.025


@dataclass
class ObjectSpec:
    """One rigid object: shape, MuJoCo half-sizes, physical properties and initial pose."""

    name: str
    shape: str
    size: tuple[float, ...]
    mass: float
    friction: float
    rgba: tuple[float, float, float, float]
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        _check_object(self, f"object {self.name!r}")

    @property
    def half_height(self) -> float:
        """Half of the object's vertical extent when upright [m]."""
        return self.size[2] if self.shape == "box" else self.size[1] if self.shape == "cylinder" else self.size[0]


@dataclass
class BasketSpec:
    """An open box standing on the table; success means coming to rest inside its fitted cylinder."""

    pos: tuple[float, float]
    yaw: float = 0.0
    half_size: float = 0.15
    height: float = 0.15

    def __post_init__(self) -> None:
        _check_basket(self, "basket")

    @property
    def distance(self) -> float:
        """Horizontal distance of the basket centre from the robot base [m]."""
        return float(math.hypot(*self.pos))

    @property
    def reachable(self) -> bool:
        """Whether the basket lies within the arm's reach (so it is placed into, not thrown into)."""
        return self.distance + 0.5 * self.half_size < UR5E_REACH

    def contains(self, point: np.ndarray) -> bool:
        """Whether a point lies inside the cylinder fitted in the basket (radius = half_size)."""
        dx, dy = point[0] - self.pos[0], point[1] - self.pos[1]
        return bool(math.hypot(dx, dy) <= self.half_size and -0.01 <= point[2] <= self.height)


@dataclass
class Scenario:
    """Objects on the table, the name of the target object, and an optional basket."""

    objects: list[ObjectSpec]
    target: str
    basket: BasketSpec | None = None
    name: str = ""

    def __post_init__(self) -> None:
        _check_scenario(self)

    @property
    def target_index(self) -> int:
        """Index of the target object in :attr:`objects`."""
        return [o.name for o in self.objects].index(self.target)

    def to_dict(self) -> dict[str, Any]:
        """The JSON-ready dictionary of this scenario (format version 1)."""
        out: dict[str, Any] = {"format": FORMAT, "version": VERSION, "name": self.name, "target": self.target}
        out["objects"] = [
            {
                "name": o.name,
                "shape": o.shape,
                "size": list(o.size),
                "mass": o.mass,
                "friction": o.friction,
                "rgba": list(o.rgba),
                "pos": list(o.pos),
                "quat": list(o.quat),
            }
            for o in self.objects
        ]
        if self.basket is not None:
            b = self.basket
            out["basket"] = {"pos": list(b.pos), "yaw": b.yaw, "half_size": b.half_size, "height": b.height}
        return out

    @classmethod
    def from_dict(cls, data: Any, source: str = "scenario") -> Scenario:
        """Parse and validate a scenario dictionary; raises ScenarioError naming the bad field."""
        if not isinstance(data, dict):
            raise ScenarioError(f"{source}: expected a JSON object at the top level, got {type(data).__name__}")
        if data.get("format", FORMAT) != FORMAT:
            raise ScenarioError(f"{source}: format must be {FORMAT!r}, got {data.get('format')!r}")
        if data.get("version", VERSION) != VERSION:
            raise ScenarioError(f"{source}: version must be {VERSION}, got {data.get('version')!r}")
        _no_unknown_keys(data, {"format", "version", "name", "target", "objects", "basket"}, source)
        raw_objects = _require(data, "objects", source)
        if not isinstance(raw_objects, list) or not raw_objects:
            raise ScenarioError(f"{source}.objects: expected a non-empty list of objects")
        objects = [_parse_object(o, f"{source}.objects[{i}]") for i, o in enumerate(raw_objects)]
        target = _require(data, "target", source)
        basket = None if data.get("basket") is None else _parse_basket(data["basket"], f"{source}.basket")
        name = data.get("name", "")
        if not isinstance(name, str):
            raise ScenarioError(f"{source}.name: expected a string, got {name!r}")
        try:
            return cls(objects=objects, target=target, basket=basket, name=name)
        except ScenarioError as err:
            raise ScenarioError(f"{source}: {err}") from None

    def save(self, path: str | Path) -> None:
        """Write this scenario as a JSON file."""
        Path(path).write_text(json.dumps(self.to_dict(), indent=2) + "\n")

    @classmethod
    def load(cls, path: str | Path) -> Scenario:
        """Read and validate a scenario JSON file."""
        return cls.from_dict(read_json(path, "scenario", ScenarioError), source=str(path))


# ----------------------------------------------------------------------------------------------
# Validation helpers: each names the field and what would be valid.


def _require(data: dict, key: str, path: str) -> Any:
    if key not in data:
        raise ScenarioError(f"{path}.{key}: missing (required)")
    return data[key]


def _no_unknown_keys(data: dict, allowed: set[str], path: str) -> None:
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise ScenarioError(f"{path}: unknown field(s) {unknown}; valid fields are {sorted(allowed)}")


def _finite(value: Any, path: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ScenarioError(f"{path}: expected a finite number, got {value!r}")
    return float(value)


def _vector(value: Any, n: int, path: str) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise ScenarioError(f"{path}: expected a list of {n} numbers, got {value!r}")
    return tuple(_finite(v, f"{path}[{i}]") for i, v in enumerate(value))


def _parse_object(raw: Any, path: str) -> ObjectSpec:
    if not isinstance(raw, dict):
        raise ScenarioError(f"{path}: expected an object, got {raw!r}")
    _no_unknown_keys(raw, {"name", "shape", "size", "mass", "friction", "rgba", "pos", "quat"}, path)
    shape = _require(raw, "shape", path)
    if shape not in SHAPE_SIZES:
        raise ScenarioError(f"{path}.shape: expected one of {sorted(SHAPE_SIZES)}, got {shape!r}")
    name = _require(raw, "name", path)
    size = _require(raw, "size", path)
    n = SHAPE_SIZES[shape]
    if not isinstance(size, (list, tuple)) or len(size) != n:
        raise ScenarioError(f"{path}.size: a {shape} takes {n} positive half-size(s) in metres, got {size!r}")
    if not isinstance(name, str):
        raise ScenarioError(f"{path}.name: expected a string, got {name!r}")
    try:
        return ObjectSpec(
            name=name,
            shape=shape,
            size=tuple(_finite(v, f"{path}.size[{i}]") for i, v in enumerate(size)),
            mass=_finite(_require(raw, "mass", path), f"{path}.mass"),
            friction=_finite(_require(raw, "friction", path), f"{path}.friction"),
            rgba=_vector(raw.get("rgba", (0.6, 0.6, 0.6, 1.0)), 4, f"{path}.rgba"),  # type: ignore[arg-type]
            pos=_vector(_require(raw, "pos", path), 3, f"{path}.pos"),  # type: ignore[arg-type]
            quat=_vector(raw.get("quat", (1.0, 0.0, 0.0, 0.0)), 4, f"{path}.quat"),  # type: ignore[arg-type]
        )
    except ScenarioError as err:  # range checks name the object; name its place in the file instead
        raise ScenarioError(str(err).replace(f"object {name!r}", path, 1)) from None


def _parse_basket(raw: Any, path: str) -> BasketSpec:
    if not isinstance(raw, dict):
        raise ScenarioError(f"{path}: expected an object, got {raw!r}")
    _no_unknown_keys(raw, {"pos", "yaw", "half_size", "height"}, path)
    kwargs = {k: _finite(raw[k], f"{path}.{k}") for k in ("yaw", "half_size", "height") if k in raw}
    try:
        return BasketSpec(pos=_vector(_require(raw, "pos", path), 2, f"{path}.pos"), **kwargs)  # type: ignore[arg-type]
    except ScenarioError as err:
        raise ScenarioError(str(err).replace("basket", path, 1)) from None


def _check_object(o: ObjectSpec, path: str) -> None:
    if not isinstance(o.name, str) or not o.name or "/" in o.name:
        raise ScenarioError(f"{path}.name: expected a non-empty string without '/', got {o.name!r}")
    if o.shape not in SHAPE_SIZES:
        raise ScenarioError(f"{path}.shape: expected one of {sorted(SHAPE_SIZES)}, got {o.shape!r}")
    if len(o.size) != SHAPE_SIZES[o.shape] or not all(0.005 <= s <= 0.3 for s in o.size):
        raise ScenarioError(
            f"{path}.size: a {o.shape} takes {SHAPE_SIZES[o.shape]} half-size(s) in [0.005, 0.3] m, got {list(o.size)}"
        )
    if not 0.001 <= o.mass <= 10.0:
        raise ScenarioError(f"{path}.mass: expected kilograms in [0.001, 10], got {o.mass}")
    if not 0.05 <= o.friction <= 3.0:
        raise ScenarioError(f"{path}.friction: expected a coefficient in [0.05, 3], got {o.friction}")
    if len(o.rgba) != 4 or not all(0.0 <= c <= 1.0 for c in o.rgba):
        raise ScenarioError(f"{path}.rgba: expected 4 numbers in [0, 1], got {list(o.rgba)}")
    if len(o.pos) != 3 or not all(math.isfinite(p) for p in o.pos) or not 0.0 <= o.pos[2] <= 1.0:
        raise ScenarioError(f"{path}.pos: expected (x, y, z) with z in [0, 1] m above the table, got {list(o.pos)}")
    norm = math.sqrt(sum(q * q for q in o.quat)) if len(o.quat) == 4 else 0.0
    if not 0.5 < norm < 2.0:
        raise ScenarioError(f"{path}.quat: expected a unit quaternion (w, x, y, z), got {list(o.quat)}")


def _check_basket(b: BasketSpec, path: str) -> None:
    if len(b.pos) != 2 or not all(math.isfinite(p) for p in b.pos) or math.hypot(*b.pos) > 2.3:
        raise ScenarioError(f"{path}.pos: expected (x, y) on the table within 2.3 m of the robot, got {list(b.pos)}")
    if not 0.05 <= b.half_size <= 0.4:
        raise ScenarioError(f"{path}.half_size: expected metres in [0.05, 0.4], got {b.half_size}")
    if not 0.03 <= b.height <= 0.5:
        raise ScenarioError(f"{path}.height: expected metres in [0.03, 0.5], got {b.height}")
    if not math.isfinite(b.yaw):
        raise ScenarioError(f"{path}.yaw: expected a finite angle in radians, got {b.yaw}")


def _check_scenario(s: Scenario) -> None:
    names = [o.name for o in s.objects]
    if not s.objects:
        raise ScenarioError("objects: expected at least one object")
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ScenarioError(f"objects: names must be unique, repeated: {duplicates}")
    if s.target not in names:
        raise ScenarioError(f"target: expected the name of one of the objects {names}, got {s.target!r}")


# ----------------------------------------------------------------------------------------------
# Samplers (seed them through a numpy Generator; same generator state, same scenario).


def yaw_quat(yaw: float) -> tuple[float, float, float, float]:
    """The (w, x, y, z) quaternion of a turn by ``yaw`` [rad] about the vertical."""
    return (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def _cube(name: str, xy: np.ndarray, yaw: float, rgba: tuple, rng: np.random.Generator) -> ObjectSpec:
    return ObjectSpec(
        name=name,
        shape="box",
        size=(CUBE_HALF,) * 3,
        mass=float(rng.uniform(0.06, 0.1)),
        friction=float(rng.uniform(0.5, 0.8)),
        rgba=rgba,
        pos=(float(xy[0]), float(xy[1]), CUBE_HALF),
        quat=yaw_quat(yaw),
    )


#: Room [m] a sampled cube keeps from the workspace walls.
WALL_CLEARANCE = 0.002


def _cube_fits(xy: np.ndarray, yaw: float) -> bool:
    """Whether a 5 cm cube at ``xy`` turned by ``yaw`` lies inside the walls (with WALL_CLEARANCE)."""
    return in_workspace(xy, CUBE_HALF * (abs(math.cos(yaw)) + abs(math.sin(yaw))) + WALL_CLEARANCE)


def _cubes_touch(a: np.ndarray, yaw_a: float, b: np.ndarray, yaw_b: float, clearance: float = 0.001) -> bool:
    """Whether two 5 cm cubes (centres, yaws) come closer than ``clearance`` (separating axes)."""
    axes = [np.array([math.cos(t), math.sin(t)]) for t in (yaw_a, yaw_a + math.pi / 2, yaw_b, yaw_b + math.pi / 2)]
    for axis in axes:
        reach = sum(CUBE_HALF * (abs(axis @ u) + abs(axis @ v)) for u, v in ((axes[0], axes[1]), (axes[2], axes[3])))
        if abs(axis @ (a - b)) >= reach + clearance:
            return False
    return True


def draw_cubic(
    rng: np.random.Generator,
    basket: BasketSpec | None = None,
    n_distractors: int | None = None,
    wall: str | None = None,
) -> Scenario:
    """One draw of the paper's cubic scene, graspable at the first look or not (the training
    scenes, :func:`pushgraspthrow.scenes.sample_cubic`, are the draws that are not).

    A 5 cm target cube boxed in by 5 cm cubes: neighbours sit flush (2-8 mm gaps) against three or
    all four of the target's sides, and 0-4 (uniformly) of the four diagonal places beside it hold a
    cube too (what else leaves a diagonal grasp between two neighbours). The cluster has a random
    position and yaw anywhere in the workspace where the target fits: a neighbour that would cross a
    wall is left out, and the wall boxes the target in on that side. 0-3 free distractor cubes may
    lie elsewhere. ``wall``: ``"side"`` puts the target square and flush (2-6 mm) against a wall drawn
    uniformly, ``"corner"`` into a corner so (what no straight push opens: the rule drags there)."""
    x0, x1, y0, y1 = WORKSPACE
    if wall is None:
        centre = _free_centre(rng)
        yaw = float(rng.uniform(-math.pi, math.pi))
    else:
        centre, yaw = _against_wall(rng, wall)
    axes = [np.array([math.cos(yaw + k * math.pi / 2), math.sin(yaw + k * math.pi / 2)]) for k in range(4)]
    open_side = int(rng.integers(4)) if rng.random() < 0.5 else None  # three sides blocked, or all four
    objects = [_cube("target", centre, yaw, TARGET_RGBA, rng)]
    step = 2 * CUBE_HALF
    places = [
        axes[k] * (step + rng.uniform(0.002, 0.008)) + axes[(k + 1) % 4] * rng.uniform(-0.008, 0.008)
        for k in range(4)
        if k != open_side
    ]
    diagonals = rng.permutation(4)[: int(rng.integers(0, 5))]
    places += [(axes[k] + axes[(k + 1) % 4]) * (step + rng.uniform(0.002, 0.008)) for k in sorted(diagonals)]
    placed = [(centre, yaw)]
    for offset in places:
        xy, turn = centre + offset, yaw + rng.uniform(-0.08, 0.08)
        # a corner cube may not touch the side neighbours beside it (their tangent offset and turn)
        if not _cube_fits(xy, turn) or any(_cubes_touch(xy, turn, *other) for other in placed):
            continue
        placed.append((xy, turn))
        rgba = DISTRACTOR_RGBAS[len(objects) % len(DISTRACTOR_RGBAS)]
        objects.append(_cube(f"cube{len(objects)}", xy, turn, rgba, rng))
    n_free = int(rng.integers(0, 4)) if n_distractors is None else n_distractors
    for _ in range(200):
        if n_free == 0:
            break
        xy = np.array([rng.uniform(x0 + 0.035, x1 - 0.035), rng.uniform(y0 + 0.035, y1 - 0.035)])
        if all(np.hypot(*(xy - np.array(o.pos[:2]))) > 0.085 for o in objects):
            rgba = DISTRACTOR_RGBAS[len(objects) % len(DISTRACTOR_RGBAS)]
            objects.append(_cube(f"cube{len(objects)}", xy, float(rng.uniform(-math.pi, math.pi)), rgba, rng))
            n_free -= 1
    return Scenario(objects=objects, target="target", basket=basket, name="cubic")


WALLS = ("side", "corner")  #: where ``draw_cubic(wall=...)`` puts the target


def _free_centre(rng: np.random.Generator) -> np.ndarray:
    """A target centre anywhere in the workspace where the target fits at any yaw."""
    x0, x1, y0, y1 = WORKSPACE
    margin = CUBE_HALF * math.sqrt(2) + WALL_CLEARANCE
    return np.array([rng.uniform(x0 + margin, x1 - margin), rng.uniform(y0 + margin, y1 - margin)])


def _against_wall(rng: np.random.Generator, wall: str) -> tuple[np.ndarray, float]:
    """A target centre and yaw square and flush against one wall (``side``) or two (``corner``)."""
    if wall not in WALLS:
        raise ScenarioError(f"wall: expected one of {WALLS} or None, got {wall!r}")
    x0, x1, y0, y1 = WORKSPACE
    yaw = float(rng.integers(4) * math.pi / 2 + rng.uniform(-0.05, 0.05))
    reach = CUBE_HALF * (abs(math.cos(yaw)) + abs(math.sin(yaw)))  # the square cube's half extent along x and y
    flush = [reach + rng.uniform(WALL_CLEARANCE, 0.006) for _ in range(2)]
    sides = [int(rng.integers(4))] if wall == "side" else [int(rng.integers(2)), 2 + int(rng.integers(2))]
    centre = _free_centre(rng)
    for n, side in enumerate(sides):
        axis, high = divmod(side, 2)  # 0, 1: the x walls (low, high); 2, 3: the y walls
        low_edge, high_edge = ((x0, x1), (y0, y1))[axis]
        centre[axis] = high_edge - flush[n] if high else low_edge + flush[n]
    return centre, yaw


def sample_basket(rng: np.random.Generator, reach: str = "near") -> BasketSpec:
    """A randomly placed basket: ``near`` (reachable, beside the workspace) or ``far`` (beyond reach).

    near: 0.45-0.62 m from the base, 65-110 deg to either side of the workspace.
    far: 1.0-1.6 m from the base, within +-25 deg of straight ahead (beyond the 0.85 m reach).
    """
    if reach == "near":
        r, az = rng.uniform(0.45, 0.62), math.radians(rng.uniform(65, 110)) * rng.choice([-1, 1])
    elif reach == "far":
        r, az = rng.uniform(1.0, 1.6), math.radians(rng.uniform(-25, 25))
    else:
        raise ScenarioError(f"basket reach: expected 'near' or 'far', got {reach!r}")
    return BasketSpec(pos=(float(r * math.cos(az)), float(r * math.sin(az))), yaw=float(az))


def single_object(
    shape: str = "box",
    size: tuple[float, ...] = (CUBE_HALF,) * 3,
    xy: tuple[float, float] = (0.45, 0.0),
    mass: float = 0.08,
    friction: float = 0.7,
    basket: BasketSpec | None = None,
) -> Scenario:
    """One upright object (the target) standing at ``xy`` on the table."""
    obj = ObjectSpec(
        name="target",
        shape=shape,
        size=tuple(size),
        mass=mass,
        friction=friction,
        rgba=TARGET_RGBA,
        pos=(xy[0], xy[1], 0.1),
    )
    obj.pos = (xy[0], xy[1], obj.half_height)
    return Scenario(objects=[obj], target="target", basket=basket, name=f"single-{shape}")


#: Household-like object classes: (shape, half-size ranges [m], mass range [kg]), upright.
HOUSEHOLD = {
    "sponge": ("box", ((0.02, 0.035), (0.03, 0.05), (0.015, 0.025)), (0.02, 0.06)),
    "block": ("box", ((0.015, 0.03), (0.015, 0.03), (0.015, 0.04)), (0.05, 0.2)),
    "can": ("cylinder", ((0.02, 0.033), (0.03, 0.06)), (0.1, 0.35)),
    "ball": ("sphere", ((0.02, 0.035),), (0.03, 0.15)),
}


def _household(name: str, kind: str, xy: np.ndarray, rgba: tuple, rng: np.random.Generator) -> ObjectSpec:
    shape, ranges, (m0, m1) = HOUSEHOLD[kind]
    size = tuple(float(rng.uniform(lo, hi)) for lo, hi in ranges)
    spec = ObjectSpec(
        name=name,
        shape=shape,
        size=size,
        mass=float(rng.uniform(m0, m1)),
        friction=float(rng.uniform(0.4, 1.0)),
        rgba=rgba,
        pos=(float(xy[0]), float(xy[1]), 0.1),
        quat=yaw_quat(float(rng.uniform(-math.pi, math.pi))),
    )
    spec.pos = (float(xy[0]), float(xy[1]), spec.half_height)
    return spec


def sample_household(
    rng: np.random.Generator, n_objects: int = 1, basket: BasketSpec | None = None, spacing: float = 0.1
) -> Scenario:
    """``n_objects`` household-like objects (sponges, blocks, cans, balls) standing at least
    ``spacing`` apart (centre to centre) in the workspace; the first is the (green) target.
    A spacing under 0.12 m may spawn the largest objects touching (the physics separates them)."""
    x0, x1, y0, y1 = WORKSPACE
    objects: list[ObjectSpec] = []
    for _ in range(200 * n_objects):
        if len(objects) == n_objects:
            break
        xy = np.array([rng.uniform(x0 + 0.06, x1 - 0.06), rng.uniform(y0 + 0.06, y1 - 0.06)])
        if all(np.hypot(*(xy - np.array(o.pos[:2]))) > spacing for o in objects):
            rgba = TARGET_RGBA if not objects else DISTRACTOR_RGBAS[len(objects) % len(DISTRACTOR_RGBAS)]
            kind = str(rng.choice(sorted(HOUSEHOLD)))
            objects.append(_household("target" if not objects else f"obj{len(objects)}", kind, xy, rgba, rng))
    return Scenario(objects=objects, target="target", basket=basket, name=f"household-{n_objects}")


def drop_pile(rng: np.random.Generator, visibility: str) -> Scenario:
    """A pile before settling: the target on the table, nine household-like objects dropped around
    (for a hidden target, onto) it (the evaluated piles, :func:`pushgraspthrow.scenes.sample_pile`,
    settle them and keep those of the asked visibility)."""
    centre = np.array([rng.uniform(0.38, 0.52), rng.uniform(-0.08, 0.08)])
    # the target is a box (a sponge) whose top view the detector knows
    target = _household("target", "sponge", centre, TARGET_RGBA, rng)
    objects = [target]
    spread = {"full": 0.09, "partial": 0.05, "hidden": 0.03}[visibility]
    kinds = sorted(HOUSEHOLD)
    for k in range(9):
        angle = rng.uniform(0, 2 * math.pi)
        r = rng.uniform(0.0, spread) if visibility == "hidden" and k < 2 else rng.uniform(spread, spread + 0.06)
        xy = centre + r * np.array([math.cos(angle), math.sin(angle)])
        xy = np.clip(xy, [0.29, -0.16], [0.61, 0.16])
        o = _household(f"obj{k + 1}", str(rng.choice(kinds)), xy, DISTRACTOR_RGBAS[k % len(DISTRACTOR_RGBAS)], rng)
        o.pos = (o.pos[0], o.pos[1], o.pos[2] + 0.06 + 0.07 * k)  # dropped one above the other
        objects.append(o)
    return Scenario(objects=objects, target="target", name=f"pile-{visibility}")


def settled_scenario(scenario: Scenario, cell, name: str) -> Scenario:
    """The scenario with the objects at their simulated rest poses."""
    objects = [
        replace(o, pos=tuple(float(v) for v in cell.object_pos(i)), quat=tuple(float(v) for v in cell.object_quat(i)))
        for i, o in enumerate(scenario.objects)
    ]
    return replace(scenario, objects=objects, name=name)
