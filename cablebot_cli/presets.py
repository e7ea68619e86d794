"""Named robots a scenario can select with `robot: <name>` instead of spelling out the geometry.

A preset is the raw mapping a scenario file would hold under `robot:` (plain lists and floats, SI units,
frame F of docs/model.md §1.1: origin at the base centroid, z down). `scenario.load_scenario` copies it into
the file's data before applying `--set` overrides and validating, so a preset is never a second source
of defaults: anything it leaves out takes the schema's default.
"""

from __future__ import annotations

import math

ICASBOT_BASE_HALF_SIDE_M = 0.59
"""a: half the side of the base triangle [R4] (base side 1.18 m)."""

ICASBOT_PLATFORM_HALF_SIDE_M = 0.085
"""b: half the side of the platform triangle [R4] (platform side 0.17 m)."""


def _circumradius(half_side_m: float) -> float:
    """Circumradius of an equilateral triangle, m, from half its side length in m: 2·(half side)/√3."""
    return 2.0 * half_side_m / math.sqrt(3.0)


def _icasbot_robot() -> dict:
    """The ICaSbot of docs/model.md §2–3 as a raw `robot` mapping.

    Geometry [R4]: a = 0.59 m and b = 0.085 m are half side lengths, so the vertices lie on circles of
    radius 2a/√3 (base) and 2b/√3 (platform). Layout [A1]: a 3-3 octahedral arrangement in which two cables
    leave each base vertex for the two nearest platform vertices; the platform triangle is rotated 180°
    relative to the base one, and its attachment points lie in the CoM plane. Cables 1..6 are V1–P2,
    V1–P3, V2–P3, V2–P1, V3–P1, V3–P2, so odd and even cables mirror each other under x → −x.
    Inertia [R5]: Table 2's 1,847,791.5 g·mm² read as CAD output, × 1e-9 → 1.8478e-3 kg·m², Izz = 2·Ixx.
    Motors: Tables 2 and 4, viscous friction [A2], the uncapped torque–speed line [R6].
    """
    a, b = ICASBOT_BASE_HALF_SIDE_M, ICASBOT_PLATFORM_HALF_SIDE_M
    base_radius, platform_radius = _circumradius(a), _circumradius(b)
    base_vertices = {
        "V1": [0.0, base_radius, 0.0],
        "V2": [-a, -base_radius / 2.0, 0.0],
        "V3": [a, -base_radius / 2.0, 0.0],
    }
    platform_vertices = {
        "P1": [0.0, -platform_radius, 0.0],
        "P2": [b, platform_radius / 2.0, 0.0],
        "P3": [-b, platform_radius / 2.0, 0.0],
    }
    cable_vertex_pairs = [("V1", "P2"), ("V1", "P3"), ("V2", "P3"), ("V2", "P1"), ("V3", "P1"), ("V3", "P2")]
    ixx_kg_m2 = 1847791.5e-9
    return {
        "frame_height": 1.2,
        "gravity": 9.81,
        "cables": [
            {"base_point": list(base_vertices[base]), "platform_point": list(platform_vertices[platform])}
            for base, platform in cable_vertex_pairs
        ],
        "platform": {"mass": 1.1, "inertia": [ixx_kg_m2, ixx_kg_m2, 2.0 * ixx_kg_m2]},
        "motors": {
            "stall_torque": 0.75,
            "no_load_speed": 286.47,
            "drum_radius": 0.015,
            "rotor_inertia": 3.30921e-6,
            "viscous_friction": 1e-4,
            "cap_at_stall": False,
        },
    }


ROBOT_PRESETS: dict[str, dict] = {"icasbot": _icasbot_robot()}
"""Preset name → raw `robot` mapping. Treat as read-only: the loader deep-copies an entry before use."""
