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


def looping_points(count):
    """Issue 14's benchmark cave, the one run in Blender beside Grotto: a looping prolate
    trochoid, x = 800t - 2400 sin t, y = 2400 cos t, z = 500 cos t - 30t in Blender's Z-up axes,
    at t_i = -pi + i * 2pi (count / 8) / (count - 1): count / 8 loops, one crossing each. Turned
    Y-up for glTF: (x, y, z) -> (x, z, -y)."""
    points = []
    for i in range(count):
        t = -math.pi + i * 2.0 * math.pi * (count / 8.0) / (count - 1)
        x = 800.0 * t - 2400.0 * math.sin(t)
        y = 2400.0 * math.cos(t)
        z = 500.0 * math.cos(t) - 30.0 * t
        points.append((round(x, 3), round(z, 3), round(-y, 3)))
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
                       "params": dict(EXPORT_PARAMS)},
        },
        "links": [
            {"from": "noise.mesh", "to": "export.mesh"},
            {"from": "spline.curve", "to": "sweep.curve"},
            {"from": "sweep.tube", "to": "noise.mesh"},
        ],
    }


TABLE2_SWEEP = {"ends": "open", "resolution": 32, "outer_radius": 300.0, "inner_radius": 250.0,
                "texture_size": 200.0}
# Table 2 says amplitude 1.0 and scale 0 (no variation). 1 cm of relief is invisible on a 250 cm
# passage, so the default cave uses a visible amplitude and a scale of ~2.5 m features.
DEFAULT_NOISE = {"amplitude": 40.0, "scale": 0.004, "seed": 0, "octaves": 3}
TABLE2_NOISE = {"amplitude": 1.0, "scale": 0.0, "seed": 0, "octaves": 1}
# The benchmark cave's noise: one octave, amplitude 20 at scale 1/250.
LOOPING_NOISE = {"amplitude": 20.0, "scale": 0.004, "seed": 0, "octaves": 1}


BOOLEAN_PARAMS = {"enabled": True, "max_triangles": 4194304, "min_fragment": 10000.0}


def carved(doc):
    """The same cave with intersections applied: Noise also displaces the tunnel, Boolean carves."""
    doc["nodes"]["boolean"] = {"type": "Boolean", "ui": {"x": 780.0, "y": 0.0},
                               "params": dict(BOOLEAN_PARAMS)}
    doc["nodes"]["export"]["ui"] = {"x": 1040.0, "y": 0.0}
    doc["links"] = sorted([
        {"from": "boolean.mesh", "to": "export.mesh"},
        {"from": "noise.mesh", "to": "boolean.solid"},
        {"from": "noise.tunnel", "to": "boolean.cut"},
        {"from": "spline.curve", "to": "sweep.curve"},
        {"from": "sweep.tube", "to": "noise.mesh"},
        {"from": "sweep.tunnel", "to": "noise.tunnel"},
    ], key=lambda l: (l["from"], l["to"]))
    return doc


# Three passages meeting at a junction near (3000, 0, 0): a main passage along x, a branch
# leaving it towards +z, and one leaving it towards -z that loops back across the main passage
# near x = 5600. The branches start inside the main passage at a smaller radius scale so their
# end caps lie wholly inside it.
BRANCHES = {
    "main": [((0, 0, 0), 1.0), ((1500, 0, 100), 1.0), ((3000, 0, 0), 1.0), ((4500, 0, -100), 1.0),
             ((6500, 0, 0), 1.0)],
    "north": [((3000, 0, 0), 0.8), ((3000, 50, 1500), 1.0), ((2600, 100, 3200), 1.0),
              ((3200, 150, 4800), 1.0)],
    "south": [((3300, 0, 30), 0.8), ((3600, -50, -1500), 1.0), ((5000, -50, -2300), 1.0),
              ((5900, 0, -800), 1.0), ((5600, 0, 900), 1.0), ((4800, 50, 2000), 1.0)],
}


def branching():
    nodes, links = {}, []
    for row, (name, points) in enumerate(sorted(BRANCHES.items())):
        y = 220.0 * row
        rows = [{"position": [float(c) for c in p], "radius_scale": s} for p, s in points]
        nodes["spline_" + name] = {"type": "Spline", "ui": {"x": 0.0, "y": y},
                                   "params": {"points": rows, "subdivisions": 16,
                                              "tangent_mode": "catmull_rom"}}
        nodes["sweep_" + name] = {"type": "Sweep", "ui": {"x": 260.0, "y": y},
                                  "params": dict(TABLE2_SWEEP)}
        nodes["noise_" + name] = {"type": "Noise", "ui": {"x": 520.0, "y": y},
                                  "params": dict(DEFAULT_NOISE)}
        links += [
            {"from": "spline_%s.curve" % name, "to": "sweep_%s.curve" % name},
            {"from": "sweep_%s.tube" % name, "to": "noise_%s.mesh" % name},
            {"from": "sweep_%s.tunnel" % name, "to": "noise_%s.tunnel" % name},
            {"from": "noise_%s.mesh" % name, "to": "tubes.meshes"},
            {"from": "noise_%s.tunnel" % name, "to": "tunnels.meshes"},
        ]
    nodes["tubes"] = {"type": "Merge", "ui": {"x": 780.0, "y": 0.0}, "params": {}}
    nodes["tunnels"] = {"type": "Merge", "ui": {"x": 780.0, "y": 220.0}, "params": {}}
    nodes["boolean"] = {"type": "Boolean", "ui": {"x": 1040.0, "y": 0.0},
                        "params": dict(BOOLEAN_PARAMS)}
    nodes["export"] = {"type": "ExportGltf", "ui": {"x": 1300.0, "y": 0.0},
                       "params": dict(EXPORT_PARAMS)}
    links += [
        {"from": "tubes.mesh", "to": "boolean.solid"},
        {"from": "tunnels.mesh", "to": "boolean.cut"},
        {"from": "boolean.mesh", "to": "export.mesh"},
    ]
    return {"format": "grotto-graph", "version": 1, "nodes": nodes,
            "links": sorted(links, key=lambda l: (l["from"], l["to"]))}


EXPORT_PARAMS = {"asset_extras": "", "gpu_instancing": False, "mesh_name": "cave"}
ROCK_PARAMS = {"radius": 40.0, "subdivisions": 3, "roughness": 0.3, "feature_count": 2.0,
               "shape": "boulder", "embed": 0.2, "seed": 0}
STALACTITE_PARAMS = {"length": 120.0, "base_radius": 22.0, "radial_segments": 12, "rings": 10,
                     "taper": 1.6, "roughness": 0.2, "seed": 0}
# Paper Table 2: object spacing 200, ground and ceiling scale 0.8-1.5.
SCATTER_PARAMS = {"spacing": 200.0, "candidates": 4, "inner_radius": 250.0, "offset_fraction": 0.8,
                  "floor_density": 0.5, "ceiling_density": 0.5, "floor_scale": [0.8, 1.5],
                  "ceiling_scale": [0.8, 1.5], "floor_up_blend": 0.0, "ceiling_up_blend": 1.0,
                  "max_slope_deg": 60.0, "seed": 0}


# Rocks a 40 cm agent can walk around (grotto check, docs/navigation.md): the floor it can walk
# is only ~2.4 m wide (the 45-degree band of the 5 m tube, narrowed by the noise), and Table 2's
# 0.8-1.5 scale of the 80 cm boulders above put one in the middle or two abreast every few
# metres along long-cave-128, closing it. Boulders of 40 cm (34-64 cm wide at that scale, up
# to 55 cm tall: the low ones are stepped over, the others walked around), on 15 % of the floor
# hits, leave it passable for every scatter seed tried (0-3).
PASSABLE_ROCK_PARAMS = dict(ROCK_PARAMS, radius=20.0)
PASSABLE_SCATTER_PARAMS = dict(SCATTER_PARAMS, floor_density=0.15)


def scattered(doc, rock=ROCK_PARAMS, scatter=SCATTER_PARAMS):
    """Adds rocks on the floor and stalactites on the ceiling of the cave that feeds the export."""
    cave = next(l["from"] for l in doc["links"] if l["to"] == "export.mesh")
    doc["nodes"]["rock"] = {"type": "Rock", "ui": {"x": 260.0, "y": 220.0},
                            "params": dict(rock)}
    doc["nodes"]["stalactite"] = {"type": "Stalactite", "ui": {"x": 260.0, "y": 440.0},
                                  "params": dict(STALACTITE_PARAMS)}
    doc["nodes"]["scatter"] = {"type": "Scatter", "ui": {"x": 520.0, "y": 220.0},
                               "params": dict(scatter)}
    doc["links"] = sorted(doc["links"] + [
        {"from": cave, "to": "scatter.cave"},
        {"from": "spline.curve", "to": "scatter.curve"},
        {"from": "rock.mesh", "to": "scatter.floor_asset"},
        {"from": "stalactite.mesh", "to": "scatter.ceiling_asset"},
        {"from": "scatter.instances", "to": "export.instances"},
    ], key=lambda l: (l["from"], l["to"]))
    return doc


def write(path, doc):
    with open(path, "w") as f:
        f.write(json.dumps(doc, indent=2, sort_keys=True) + "\n")


if __name__ == "__main__":
    # The default graph runs all five stages: the crossing is carved, and Scatter places its
    # assets on the carved cave.
    write("graphs/paper-default.json",
          scattered(carved(graph(PAPER_POINTS, TABLE2_SWEEP, DEFAULT_NOISE)),
                    PASSABLE_ROCK_PARAMS, PASSABLE_SCATTER_PARAMS))
    write("graphs/paper-table2.json", graph(PAPER_POINTS, TABLE2_SWEEP, TABLE2_NOISE))
    write("graphs/long-cave-128.json", scattered(graph(long_cave_points(), TABLE2_SWEEP, DEFAULT_NOISE),
                                                 PASSABLE_ROCK_PARAMS, PASSABLE_SCATTER_PARAMS))
    write("graphs/self-crossing.json", carved(graph(PAPER_POINTS, TABLE2_SWEEP, DEFAULT_NOISE)))
    write("graphs/branching.json", branching())
    write("graphs/looping-128.json",
          scattered(carved(graph(looping_points(128), TABLE2_SWEEP, LOOPING_NOISE)),
                    PASSABLE_ROCK_PARAMS, dict(PASSABLE_SCATTER_PARAMS, candidates=1)))
