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
        "version": 2,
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
    """Three passages, each a Subgraph of lib/passage.json, carved into one cave. Same cave as the
    flat graph with three Spline -> Sweep -> Noise chains it replaces: the flattened ids
    (passage_main/noise...) sort like the old ones (noise_main...), so Merge joins the meshes in
    the same order."""
    nodes, links = {}, []
    for row, (name, points) in enumerate(sorted(BRANCHES.items())):
        rows = [{"position": [float(c) for c in p], "radius_scale": s} for p, s in points]
        params = {"path": "lib/passage.json", "points": rows, "outer_radius": 300.0,
                  "inner_radius": 250.0, "amplitude": DEFAULT_NOISE["amplitude"],
                  "noise_scale": DEFAULT_NOISE["scale"]}
        nodes["passage_" + name] = {"type": "Subgraph", "ui": {"x": 0.0, "y": 220.0 * row},
                                    "params": params}
        links += [
            {"from": "passage_%s.tube" % name, "to": "tubes.meshes"},
            {"from": "passage_%s.tunnel" % name, "to": "tunnels.meshes"},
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
    doc = {"format": "grotto-graph", "version": 2, "nodes": nodes,
           "links": sorted(links, key=lambda l: (l["from"], l["to"]))}
    return with_seed(doc, ["passage_%s.seed" % n for n in sorted(BRANCHES)])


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


SEED_RANGE = (0.0, 4294967295.0)


def exposed(type_, default, drives, doc, unit="", lo=None, hi=None, soft=None):
    """An exposed param as graph/serialize.cpp writes it (drives sorted; bounds as floats)."""
    p = {"type": type_, "default": default, "doc": doc, "unit": unit, "drives": sorted(drives)}
    if lo is not None:
        p["min"], p["max"] = float(lo), float(hi)
    if soft is not None:
        p["soft_min"], p["soft_max"] = float(soft[0]), float(soft[1])
    return p


def drive(doc, name, param):
    """Moves node params into the interface: the interface holds a driven param's value."""
    iface = doc.setdefault("interface", {}).setdefault("params", {})
    iface[name] = param
    for target in param["drives"]:
        node, key = target.split(".")
        doc["nodes"][node]["params"].pop(key, None)
    return doc


def with_seed(doc, drives):
    """Every shipped top-level graph exposes `seed` (docs/graph-format.md)."""
    return drive(doc, "seed", exposed("int", 0, drives, "Seed of the cave's variation", "",
                                      *SEED_RANGE, soft=(0, 100)))


# graphs/lib/passage.json: one passage, Spline -> Sweep -> Noise, as a reusable node.
def passage():
    doc = graph(PAPER_POINTS[:2], TABLE2_SWEEP, DEFAULT_NOISE)
    del doc["nodes"]["export"]
    doc["links"] = [
        {"from": "spline.curve", "to": "sweep.curve"},
        {"from": "sweep.tube", "to": "noise.mesh"},
        {"from": "sweep.tunnel", "to": "noise.tunnel"},
    ]
    rows = doc["nodes"]["spline"]["params"]["points"]
    drive(doc, "points", exposed("table", rows, ["spline.points"],
                                 "Control points the passage runs through, in order", "cm",
                                 2, 4096))
    drive(doc, "outer_radius", exposed("float", 300.0, ["sweep.outer_radius"],
                                       "Outer radius of the tube (its wall's outside)", "cm",
                                       1, 1e6, soft=(50, 1000)))
    drive(doc, "inner_radius", exposed("float", 250.0, ["sweep.inner_radius"],
                                       "Radius of the passage itself (less than outer_radius)",
                                       "cm", 0.5, 1e6, soft=(40, 900)))
    drive(doc, "amplitude", exposed("float", DEFAULT_NOISE["amplitude"], ["noise.amplitude"],
                                    "Largest displacement of the walls by noise", "cm", 0, 1e5,
                                    soft=(0, 150)))
    drive(doc, "noise_scale", exposed("float", DEFAULT_NOISE["scale"], ["noise.scale"],
                                      "Spatial frequency of the noise", "1/cm", 0, 10,
                                      soft=(0, 0.02)))
    drive(doc, "seed", exposed("int", 0, ["noise.seed"], "Seed of the walls' noise", "",
                               *SEED_RANGE, soft=(0, 100)))
    doc["interface"]["outputs"] = {
        "curve": {"type": "Curve", "doc": "The passage's spline samples", "from": "spline.curve"},
        "tube": {"type": "Mesh", "doc": "The noisy thick-walled tube (Boolean's solid)",
                 "from": "noise.mesh"},
        "tunnel": {"type": "Mesh", "doc": "The noisy passage volume (Boolean's cut)",
                   "from": "noise.tunnel"},
    }
    return doc


# graphs/lib/dressing.json: rocks on the floor and stalactites on the ceiling of a cave.
def dressing():
    nodes = {
        "rock": {"type": "Rock", "ui": {"x": 0.0, "y": 220.0}, "params": dict(ROCK_PARAMS)},
        "stalactite": {"type": "Stalactite", "ui": {"x": 0.0, "y": 440.0},
                       "params": dict(STALACTITE_PARAMS)},
        "scatter": {"type": "Scatter", "ui": {"x": 260.0, "y": 220.0},
                    "params": dict(SCATTER_PARAMS)},
    }
    doc = {"format": "grotto-graph", "version": 2, "nodes": nodes, "links": [
        {"from": "rock.mesh", "to": "scatter.floor_asset"},
        {"from": "stalactite.mesh", "to": "scatter.ceiling_asset"},
    ]}
    drive(doc, "spacing", exposed("float", SCATTER_PARAMS["spacing"], ["scatter.spacing"],
                                  "Distance between placements along the curve", "cm", 0.01, 1e6,
                                  soft=(25, 1000)))
    drive(doc, "floor_density", exposed("float", 0.5, ["scatter.floor_density"],
                                        "Probability that a floor hit gets a rock", "", 0, 1))
    drive(doc, "ceiling_density", exposed("float", 0.5, ["scatter.ceiling_density"],
                                          "Probability that a ceiling hit gets a stalactite", "",
                                          0, 1))
    drive(doc, "seed", exposed("int", 0, ["rock.seed", "scatter.seed", "stalactite.seed"],
                               "Seed of the placements and of the assets' shapes", "",
                               *SEED_RANGE, soft=(0, 100)))
    doc["interface"]["inputs"] = {
        "cave": {"type": "Mesh", "doc": "The final cave mesh the rays hit", "to": ["scatter.cave"]},
        "curve": {"type": "Curve", "doc": "A passage's curve, sampled every spacing cm",
                  "to": ["scatter.curve"]},
    }
    doc["interface"]["outputs"] = {
        "instances": {"type": "Instances", "doc": "Placed rocks and stalactites",
                      "from": "scatter.instances"},
        "rays": {"type": "Lines", "doc": "The rays cast (paper Figure 4), for debugging",
                 "from": "scatter.rays"},
    }
    return doc


def write(path, doc):
    with open(path, "w") as f:
        f.write(json.dumps(doc, indent=2, sort_keys=True) + "\n")


if __name__ == "__main__":
    # The default graph runs all five stages: the crossing is carved, and Scatter places its
    # assets on the carved cave.
    scattered_seed = ["noise.seed", "scatter.seed"]
    write("graphs/paper-default.json",
          with_seed(scattered(carved(graph(PAPER_POINTS, TABLE2_SWEEP, DEFAULT_NOISE)),
                              PASSABLE_ROCK_PARAMS, PASSABLE_SCATTER_PARAMS), scattered_seed))
    write("graphs/paper-table2.json",
          with_seed(graph(PAPER_POINTS, TABLE2_SWEEP, TABLE2_NOISE), ["noise.seed"]))
    write("graphs/long-cave-128.json",
          with_seed(scattered(graph(long_cave_points(), TABLE2_SWEEP, DEFAULT_NOISE),
                              PASSABLE_ROCK_PARAMS, PASSABLE_SCATTER_PARAMS), scattered_seed))
    write("graphs/self-crossing.json",
          with_seed(carved(graph(PAPER_POINTS, TABLE2_SWEEP, DEFAULT_NOISE)), ["noise.seed"]))
    write("graphs/branching.json", branching())
    write("graphs/looping-128.json",
          with_seed(scattered(carved(graph(looping_points(128), TABLE2_SWEEP, LOOPING_NOISE)),
                              PASSABLE_ROCK_PARAMS, dict(PASSABLE_SCATTER_PARAMS, candidates=1)),
                    scattered_seed))
    write("graphs/lib/passage.json", passage())
    write("graphs/lib/dressing.json", dressing())
