#!/usr/bin/env python3
"""Writes the example graphs under graphs/. Deterministic: rerun after changing a node's params.

The files are also valid hand-editable graphs; this script only saves typing and keeps the
long benchmark cave reproducible. Run from the repository root: scripts/make-example-graphs.py
"""
import json
import math
import random

# A cave of 10 control points whose passage crosses itself: the segment from point 6 to 7 runs
# back through the first segment near x = 1450 cm, at nearly the same height.
PAPER_POINTS = [
    (0, 0, 0), (1500, 0, 0), (3000, 100, 800), (3300, 200, 2400), (2100, 250, 3300),
    (900, 150, 2700), (1200, 60, 1200), (1700, 0, -1200), (3000, -100, -2400), (4600, -200, -2100),
]


def long_cave_points(count=128, seed=7):
    """A meandering passage: a seeded random walk of ~15 m steps with smooth heading changes."""
    rng = random.Random(seed)
    x = y = z = 0.0
    heading, pitch = 0.0, 0.0
    points = []
    for _ in range(count):
        points.append((round(x, 1), round(y, 1), round(z, 1)))
        heading += rng.uniform(-0.6, 0.6)
        pitch = max(-0.25, min(0.25, pitch + rng.uniform(-0.1, 0.1)))
        step = rng.uniform(1200, 1800)
        x += step * math.cos(heading) * math.cos(pitch)
        z += step * math.sin(heading) * math.cos(pitch)
        y += step * math.sin(pitch)
    return points


def graph(points, sweep, noise, subdivisions=16):
    rows = [{"position": [float(c) for c in p], "radius_scale": 1.0} for p in points]
    return {
        "format": "grotto-graph",
        "version": 1,
        "nodes": {
            "spline": {"type": "Spline", "ui": {"x": 0.0, "y": 0.0},
                       "params": {"points": rows, "subdivisions": subdivisions,
                                  "tangent_mode": "catmull_rom"}},
            "sweep": {"type": "Sweep", "ui": {"x": 260.0, "y": 0.0}, "params": sweep},
            "noise": {"type": "Noise", "ui": {"x": 520.0, "y": 0.0}, "params": noise},
            "export": {"type": "ExportGltf", "ui": {"x": 780.0, "y": 0.0},
                       "params": {"mesh_name": "cave"}},
        },
        "links": [
            {"from": "noise.mesh", "to": "export.mesh"},
            {"from": "spline.curve", "to": "sweep.curve"},
            {"from": "sweep.tube", "to": "noise.mesh"},
        ],
    }


TABLE2_SWEEP = {"resolution": 32, "outer_radius": 300.0, "inner_radius": 250.0, "texture_size": 200.0}
# Table 2 says amplitude 1.0 and scale 0 (no variation). 1 cm of relief is invisible on a 250 cm
# passage, so the default cave uses a visible amplitude and a scale of ~2.5 m features.
DEFAULT_NOISE = {"amplitude": 40.0, "scale": 0.004, "seed": 0, "octaves": 3}
TABLE2_NOISE = {"amplitude": 1.0, "scale": 0.0, "seed": 0, "octaves": 1}


def write(path, doc):
    with open(path, "w") as f:
        f.write(json.dumps(doc, indent=2, sort_keys=True) + "\n")


if __name__ == "__main__":
    write("graphs/paper-default.json", graph(PAPER_POINTS, TABLE2_SWEEP, DEFAULT_NOISE))
    write("graphs/paper-table2.json", graph(PAPER_POINTS, TABLE2_SWEEP, TABLE2_NOISE))
    write("graphs/long-cave-128.json", graph(long_cave_points(), TABLE2_SWEEP, DEFAULT_NOISE))
