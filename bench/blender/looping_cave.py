"""Issue 14's benchmark cave in Blender 3.4 Geometry Nodes: the same cave as
graphs/looping-128.json (or the graph for another N that bench/compare-blender.sh writes),
built as one node tree on a Bezier curve, evaluated and exported as glTF with its instances.

Run in Blender's background mode (bench/compare-blender.sh does it for you):

    blender -b --factory-startup --python-exit-code 1 -P bench/blender/looping_cave.py -- \
        --count 8 -o out/blender-8.glb [--graph GRAPH.json] [--render out/blender-8.png]

With a pyenv or venv python3 first on PATH, a system Blender's embedded Python takes that
prefix and loses the system packages (numpy, which the glTF exporter needs): run it with
PATH=/usr/bin:$PATH, as compare-blender.sh does.

The control points are scripts/make-example-graphs.py's `looping_points(count)` (imported, not
copied), or the Spline points of --graph, turned back from glTF's Y-up to Blender's Z-up
((x, y, z) -> (x, -z, y)); the exporter turns them Y-up again, so both .glb files share axes.

What the tree does, and how it matches Grotto's nodes (docs/benchmarks.md, "Grotto beside
Blender"):
- Spline: a Bezier curve whose handles are p -/+ m/3 for the Catmull-Rom tangents m (one-sided
  at the ends), i.e. the same cubic Hermite segments, 16 samples per segment (resolution_u),
  minimum twist (rotation-minimising frames).
- Sweep: Curve to Mesh with a 32-point circle of radius 300 (outer hull, caps filled) and of
  radius 250 (the tunnel, caps filled). Grotto sweeps a thick-walled tube and its tunnel; here
  the solid is the filled outer hull, which is the same solid once the tunnel is cut out. The
  hull's curve is trimmed by END_TRIM cm at each end, so the tunnel's end caps lie outside the
  hull's and the passage opens at both ends as Sweep's `ends: open` (coplanar caps that noise
  moves apart could leave a membrane).
- Noise: Set Position, each vertex moved along its normal n by clamp(D(p).n, -A, A), D three
  channels of one octave of Perlin noise (Noise Texture colour, detail 0) at scale 1/250,
  amplitude A = 20 cm: Grotto's displacement (nodes/kernels/noise.hpp) with Blender's noise.
- Boolean: Mesh Boolean, Difference, Self Intersection on (the hull crosses itself N/8 times):
  the union of the hull minus the union of the tunnel, as Grotto's Boolean (docs/boolean.md);
  then Triangulate (Beauty), as Grotto writes triangles.
- Scatter: a point every 200 cm of the curve (one candidate, moved sideways by up to
  0.8 x 250 cm), one ray down and one up against the carved cave; floor hits within 60 degrees
  of horizontal get a rock (an icosphere of 1,280 triangles, radius 20) with probability 0.15,
  ceiling hits a stalactite (a 12-sided cone, 10 rings, radius 22, length 120) with
  probability 0.5, scale 0.8-1.5. Random draws differ from Grotto's, so the counts differ a
  little.
- Export: the evaluated cave copied once into a plain mesh object and each instance into an
  object sharing its asset's mesh (as_plain_objects says why), then glTF binary: each
  instance is a glTF node referencing one of two shared meshes, as Grotto's ExportGltf writes.

It prints one machine-readable line on stdout:
    BLENDER_BENCH {"count": 8, "eval_s": ..., "export_s": ..., "total_s": ..., ...}
eval_s is the depsgraph evaluation of the tree, export_s the copy and the glTF export, total_s
both; Blender's start-up and the tree's construction are not in them (compare-blender.sh also
times the whole process). --render writes a Workbench picture after the timed part.
"""
import argparse
import importlib.util
import json
import math
import os
import sys
import time

import bmesh
import bpy
import mathutils
import numpy  # Blender's glTF exporter needs it too

SUBDIVISIONS = 16      # samples per segment (Grotto Spline `subdivisions`)
RESOLUTION = 32        # points around the profile (Sweep `resolution`)
OUTER_RADIUS = 300.0   # cm (Sweep `outer_radius`)
INNER_RADIUS = 250.0   # cm (Sweep `inner_radius`): the passage
AMPLITUDE = 20.0       # cm (Noise `amplitude`, one octave)
NOISE_SCALE = 1.0 / 250.0  # 1/cm (Noise `scale`)
END_TRIM = 40.0        # cm cut off each end of the hull's curve (see above)
SPACING = 200.0        # cm (Scatter `spacing`, one candidate)
OFFSET_FRACTION = 0.8  # Scatter `offset_fraction`
RAY_LENGTH = 1000.0    # cm, longer than the passage is wide
MAX_SLOPE_DEG = 60.0   # Scatter `max_slope_deg`
FLOOR_DENSITY = 0.15   # Scatter `floor_density`
CEILING_DENSITY = 0.5  # Scatter `ceiling_density`
SCALE_RANGE = (0.8, 1.5)
ROCK_RADIUS = 20.0     # Rock `radius`; icosphere level 4 = 1,280 triangles like Grotto's rock
ROCK_EMBED = 0.2       # Rock `embed`: fraction of the radius sunk into the floor
STALACTITE = {"vertices": 12, "rings": 10, "radius": 22.0, "length": 120.0}

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(prog="looping_cave.py", description=__doc__.split("\n")[0])
    p.add_argument("--count", type=int, default=8, help="control points N (N/8 crossings)")
    p.add_argument("--graph", help="take the control points from this Grotto graph's Spline")
    p.add_argument("-o", "--output", required=True, help="output .glb")
    p.add_argument("--render", help="also write a PNG preview of the cave from above")
    return p.parse_args(argv)


def control_points_y_up(args):
    """glTF Y-up control points, from --graph or scripts/make-example-graphs.py."""
    if args.graph:
        with open(args.graph) as f:
            doc = json.load(f)
        spline = next(n for n in doc["nodes"].values() if n["type"] == "Spline")
        return [tuple(row["position"]) for row in spline["params"]["points"]]
    path = os.path.join(REPO, "scripts", "make-example-graphs.py")
    spec = importlib.util.spec_from_file_location("make_example_graphs", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.looping_points(args.count)


def catmull_rom_tangents(points):
    """Grotto's Spline `catmull_rom` tangents (nodes/kernels/spline.cpp), one-sided at the ends."""
    last = len(points) - 1
    out = []
    for i in range(len(points)):
        a = points[max(i - 1, 0)]
        b = points[min(i + 1, last)]
        half = 1.0 if i in (0, last) else 0.5
        out.append(tuple((bb - aa) * half for aa, bb in zip(a, b)))
    return out


def make_curve(points):
    """A Bezier curve through the points: handles p -/+ m/3 give the Hermite segments. The object
    is not linked to the scene (so it is not exported); the cave's tree reads it by Object Info."""
    data = bpy.data.curves.new("looping_path", "CURVE")
    data.dimensions = "3D"
    data.resolution_u = SUBDIVISIONS
    data.twist_mode = "MINIMUM"
    spline = data.splines.new("BEZIER")
    spline.bezier_points.add(len(points) - 1)
    for bp, p, m in zip(spline.bezier_points, points, catmull_rom_tangents(points)):
        bp.handle_left_type = bp.handle_right_type = "FREE"
        bp.co = p
        bp.handle_left = tuple(c - t / 3.0 for c, t in zip(p, m))
        bp.handle_right = tuple(c + t / 3.0 for c, t in zip(p, m))
    return bpy.data.objects.new("looping_path", data)


def make_assets():
    """The rock and the stalactite as plain mesh objects, not linked to the scene. Instance on
    Points instances them as objects (Object Info, As Instance): Blender 3.4's glTF exporter
    writes object instances as nodes sharing one mesh, but not instances of geometry made in
    the tree (it only walks depsgraph.object_instances of real objects)."""
    bm = bmesh.new()
    bmesh.ops.create_icosphere(bm, subdivisions=4, radius=ROCK_RADIUS)
    bmesh.ops.translate(bm, verts=bm.verts, vec=(0.0, 0.0, -ROCK_EMBED * ROCK_RADIUS))
    rock = bpy.data.meshes.new("rock")
    bm.to_mesh(rock)
    bm.free()
    # Base ring on the ceiling (z = 0), tip hanging straight down (Scatter's ceiling_up_blend 1).
    n, rings = STALACTITE["vertices"], STALACTITE["rings"]
    verts, faces = [], []
    for r in range(rings):
        radius = STALACTITE["radius"] * (1.0 - r / rings)
        z = -STALACTITE["length"] * r / rings
        verts += [(radius * math.cos(2 * math.pi * k / n), radius * math.sin(2 * math.pi * k / n),
                   z) for k in range(n)]
    verts.append((0.0, 0.0, -STALACTITE["length"]))
    for r in range(rings - 1):
        faces += [(r * n + k, r * n + (k + 1) % n, (r + 1) * n + (k + 1) % n, (r + 1) * n + k)
                  for k in range(n)]
    tip = len(verts) - 1
    faces += [((rings - 1) * n + k, (rings - 1) * n + (k + 1) % n, tip) for k in range(n)]
    faces.append(tuple(reversed(range(n))))
    stalactite = bpy.data.meshes.new("stalactite")
    stalactite.from_pydata(verts, [], faces)
    stalactite.validate()
    return bpy.data.objects.new("rock", rock), bpy.data.objects.new("stalactite", stalactite)


class Tree:
    """A thin helper over a node group: add nodes, link sockets by name or index."""

    def __init__(self, name):
        self.group = bpy.data.node_groups.new(name, "GeometryNodeTree")
        self.group.inputs.new("NodeSocketGeometry", "Geometry")
        self.group.outputs.new("NodeSocketGeometry", "Geometry")

    def node(self, kind, inputs=None, **props):
        n = self.group.nodes.new(kind)
        for key, value in props.items():
            setattr(n, key, value)
        for key, value in (inputs or {}).items():
            socket = self.socket(n.inputs, key)
            if isinstance(value, bpy.types.NodeSocket):
                self.group.links.new(value, socket)
            else:
                socket.default_value = value
        return n

    @staticmethod
    def socket(sockets, key):
        """By index, or by name among the sockets the node's mode makes available."""
        if isinstance(key, int):
            return sockets[key]
        for s in sockets:
            if s.name == key and s.enabled:
                return s
        raise KeyError("no available socket %r" % key)

    def out(self, n, key=0):
        return self.socket(n.outputs, key)

    def math(self, op, a, b):
        return self.out(self.node("ShaderNodeMath", {0: a, 1: b}, operation=op))

    def vmath(self, op, a, b=None, out=0):
        inputs = {0: a}
        if b is not None:
            inputs[3 if op == "SCALE" else 1] = b
        return self.out(self.node("ShaderNodeVectorMath", inputs, operation=op), out)


def displaced(t, mesh):
    """Grotto's Noise: each vertex moves along its normal by clamp(D(p).n, -A, A)."""
    noise = t.node("ShaderNodeTexNoise", {"Scale": NOISE_SCALE, "Detail": 0.0},
                   noise_dimensions="3D")
    field = t.vmath("SUBTRACT", t.out(noise, "Color"), (0.5, 0.5, 0.5))
    field = t.vmath("SCALE", field, 2.0 * AMPLITUDE)
    normal = t.out(t.node("GeometryNodeInputNormal"))
    amount = t.vmath("DOT_PRODUCT", field, normal, out="Value")
    amount = t.out(t.node("ShaderNodeClamp", {"Value": amount, "Min": -AMPLITUDE,
                                              "Max": AMPLITUDE}))
    offset = t.vmath("SCALE", normal, amount)
    return t.out(t.node("GeometryNodeSetPosition", {"Geometry": mesh, "Offset": offset}))


def scattered(t, points, cave, direction, density, max_normal_z, seed, asset, rotation):
    """Instances of `asset` where a ray along `direction` from each point hits the cave."""
    ray = t.node("GeometryNodeRaycast", {"Target Geometry": cave, "Ray Direction": direction,
                                         "Ray Length": RAY_LENGTH})
    hit = t.node("GeometryNodeCaptureAttribute", {"Geometry": points,
                                                  "Value": t.out(ray, "Is Hit")},
                 data_type="BOOLEAN", domain="POINT")
    normal = t.node("GeometryNodeCaptureAttribute", {"Geometry": t.out(hit, "Geometry"),
                                                     "Value": t.out(ray, "Hit Normal")},
                    data_type="FLOAT_VECTOR", domain="POINT")
    moved = t.node("GeometryNodeSetPosition", {"Geometry": t.out(normal, "Geometry"),
                                               "Position": t.out(ray, "Hit Position")})
    lucky = t.node("FunctionNodeRandomValue", {"Probability": density, "Seed": seed},
                   data_type="BOOLEAN")
    z = t.out(t.node("ShaderNodeSeparateXYZ", {0: t.out(normal, "Attribute")}), "Z")
    # Floor: normal.z >= cos(max slope); ceiling (max_normal_z < 0): normal.z <= -cos(max slope).
    flat = t.math("GREATER_THAN", t.math("MULTIPLY", z, math.copysign(1.0, max_normal_z)),
                  abs(max_normal_z) - 1e-6)
    select = t.node("FunctionNodeBooleanMath", {0: t.out(hit, "Attribute"),
                                                1: t.out(lucky, 3)}, operation="AND")
    select = t.node("FunctionNodeBooleanMath", {0: t.out(select), 1: flat}, operation="AND")
    scale = t.node("FunctionNodeRandomValue", {"Min": SCALE_RANGE[0], "Max": SCALE_RANGE[1],
                                               "Seed": seed + 1}, data_type="FLOAT")
    if rotation is None:
        rotation = t.out(t.node("FunctionNodeAlignEulerToVector",
                                {"Vector": t.out(normal, "Attribute")}, axis="Z"))
    return t.out(t.node("GeometryNodeInstanceOnPoints", {
        "Points": t.out(moved), "Selection": t.out(select), "Instance": asset,
        "Rotation": rotation, "Scale": t.out(scale, 1)}))


def object_info(t, obj, as_instance=False):
    info = t.node("GeometryNodeObjectInfo", {"As Instance": as_instance},
                  transform_space="ORIGINAL")
    info.inputs["Object"].default_value = obj
    return t.out(info, "Geometry")


def build_tree(path, rock, stalactite):
    t = Tree("looping_cave")
    curve = object_info(t, path)
    length = t.out(t.node("GeometryNodeCurveLength", {"Curve": curve}))
    trimmed = t.node("GeometryNodeTrimCurve", mode="LENGTH")
    t.group.links.new(curve, t.socket(trimmed.inputs, "Curve"))
    t.socket(trimmed.inputs, "Start").default_value = END_TRIM
    t.group.links.new(t.math("SUBTRACT", length, END_TRIM), t.socket(trimmed.inputs, "End"))

    def circle(radius):
        return t.out(t.node("GeometryNodeCurvePrimitiveCircle",
                            {"Resolution": RESOLUTION, "Radius": radius}, mode="RADIUS"))

    hull = t.out(t.node("GeometryNodeCurveToMesh", {"Curve": t.out(trimmed),
                                                    "Profile Curve": circle(OUTER_RADIUS),
                                                    "Fill Caps": True}))
    tunnel = t.out(t.node("GeometryNodeCurveToMesh", {"Curve": curve,
                                                      "Profile Curve": circle(INNER_RADIUS),
                                                      "Fill Caps": True}))
    boolean = t.node("GeometryNodeMeshBoolean", {"Self Intersection": True},
                     operation="DIFFERENCE")
    t.group.links.new(displaced(t, hull), t.socket(boolean.inputs, "Mesh 1"))
    t.group.links.new(displaced(t, tunnel), t.socket(boolean.inputs, "Mesh 2"))
    # Triangles, as Grotto writes: the exporter's own split of the Boolean's n-gons (some
    # concave, some with a hole bridged) left edges shared by 3 triangles.
    cave = t.out(t.node("GeometryNodeTriangulate", {"Mesh": t.out(boolean, "Mesh")},
                        quad_method="BEAUTY", ngon_method="BEAUTY"))

    samples = t.node("GeometryNodeCurveToPoints", {"Curve": curve, "Length": SPACING},
                     mode="LENGTH")
    # One candidate per sample, moved sideways (horizontal, across the passage) by a random
    # amount within offset_fraction x the passage radius, as Grotto's Scatter does.
    side = t.vmath("NORMALIZE", t.vmath("CROSS_PRODUCT", t.out(samples, "Tangent"),
                                        (0.0, 0.0, 1.0)))
    lateral = t.node("FunctionNodeRandomValue", {"Min": -OFFSET_FRACTION * INNER_RADIUS,
                                                 "Max": OFFSET_FRACTION * INNER_RADIUS,
                                                 "Seed": 20}, data_type="FLOAT")
    points = t.out(t.node("GeometryNodeSetPosition", {
        "Geometry": t.out(samples, "Points"), "Offset": t.vmath("SCALE", side,
                                                                 t.out(lateral, 1))}))
    cos_slope = math.cos(math.radians(MAX_SLOPE_DEG))
    floor = scattered(t, points, cave, (0.0, 0.0, -1.0), FLOOR_DENSITY, cos_slope, 0,
                      object_info(t, rock, True), None)
    ceiling = scattered(t, points, cave, (0.0, 0.0, 1.0), CEILING_DENSITY, -cos_slope, 10,
                        object_info(t, stalactite, True), (0.0, 0.0, 0.0))

    join = t.node("GeometryNodeJoinGeometry")
    for geometry in (cave, floor, ceiling):
        t.group.links.new(geometry, join.inputs[0])
    t.group.links.new(t.out(join), t.node("NodeGroupOutput").inputs[0])
    return t.group


def as_plain_objects(cave, depsgraph):
    """The evaluated cave as objects the 3.4 exporter writes well: the carved mesh as a plain
    mesh object, each instance as an object sharing its asset's mesh. The exporter's own
    `export_apply` path calls to_mesh(preserve_all_data_layers=True), which evaluates the whole
    tree a second time, and it skips the instances of a geometry-nodes object; this copies the
    evaluated mesh once (new_from_object) and the instance transforms, and unlinks the
    modifier's object. Returns the new objects, the cave first."""
    evaluated = cave.evaluated_get(depsgraph)
    placed = [(d.object.original.data, d.matrix_world.copy())
              for d in depsgraph.object_instances
              if d.is_instance and d.parent and d.parent.original == cave]
    mesh = bpy.data.meshes.new_from_object(evaluated)
    mesh.name = "cave"
    scene = bpy.context.scene.collection
    scene.objects.unlink(cave)
    out = [bpy.data.objects.new("cave", mesh)]
    for data, matrix in placed:
        obj = bpy.data.objects.new(data.name, data)
        obj.matrix_world = matrix
        out.append(obj)
    for obj in out:
        scene.objects.link(obj)
    return out


def render_preview(obj, path):
    """A Workbench picture of the exported objects for a human check: a plan view from above,
    cut at the cave's mid-height (the camera's near clip plane), so the passage floor and the
    carved crossings show."""
    scene = bpy.context.scene
    corners = [obj.matrix_world @ mathutils.Vector(c) for c in obj.bound_box]
    lo = [min(c[i] for c in corners) for i in range(3)]
    hi = [max(c[i] for c in corners) for i in range(3)]
    centre = [(a + b) / 2 for a, b in zip(lo, hi)]
    width, depth = hi[0] - lo[0], hi[1] - lo[1]
    cam_data = bpy.data.cameras.new("preview")
    cam_data.type = "ORTHO"
    cam_data.ortho_scale = max(width, depth) * 1.05
    cam_data.clip_start = 1000.0 + hi[2] - centre[2]
    cam_data.clip_end = 1e6
    cam = bpy.data.objects.new("preview", cam_data)
    scene.collection.objects.link(cam)
    cam.location = (centre[0], centre[1], hi[2] + 1000.0)
    scene.camera = cam
    scene.render.engine = "BLENDER_WORKBENCH"
    scene.display.shading.light = "STUDIO"
    scene.display.shading.show_cavity = True
    scene.display.shading.show_backface_culling = False
    scene.render.resolution_x = 1600 if width >= depth else int(1600 * width / depth)
    scene.render.resolution_y = int(1600 * depth / width) if width >= depth else 1600
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)


def main():
    args = parse_args()
    points = [(x, -z, y) for x, y, z in control_points_y_up(args)]
    if len(points) < 2:
        raise SystemExit("looping_cave.py: need at least 2 control points")
    for obj in list(bpy.data.objects):  # the factory scene's cube, camera and light
        bpy.data.objects.remove(obj)
    rock, stalactite = make_assets()
    cave = bpy.data.objects.new("cave_tree", bpy.data.meshes.new("cave_tree"))
    bpy.context.scene.collection.objects.link(cave)
    modifier = cave.modifiers.new("looping_cave", "NODES")
    modifier.node_group = build_tree(make_curve(points), rock, stalactite)

    t0 = time.perf_counter()
    depsgraph = bpy.context.evaluated_depsgraph_get()
    t1 = time.perf_counter()
    exported = as_plain_objects(cave, depsgraph)
    bpy.ops.export_scene.gltf(filepath=os.path.abspath(args.output), export_format="GLB",
                              export_apply=False, export_yup=True, export_normals=True,
                              export_texcoords=False, export_materials="NONE",
                              export_animations=False, export_extras=False)
    t2 = time.perf_counter()
    instances = len(exported) - 1
    # Edges of the exported cave not shared by exactly two faces, in Blender's own topology
    # (before the .glb welds equal positions): 0 for a closed 2-manifold mesh.
    mesh = exported[0].data
    loop_edges = numpy.empty(len(mesh.loops), dtype=numpy.int64)
    mesh.loops.foreach_get("edge_index", loop_edges)
    uses = numpy.bincount(loop_edges, minlength=len(mesh.edges))
    open_edges = int(numpy.count_nonzero(uses != 2))
    print("BLENDER_BENCH " + json.dumps({
        "count": len(points), "eval_s": round(t1 - t0, 4), "export_s": round(t2 - t1, 4),
        "total_s": round(t2 - t0, 4), "blender": bpy.app.version_string,
        "instances": instances, "cave_edges_not_two_faces": open_edges,
        "output": args.output}, sort_keys=True))
    sys.stdout.flush()
    if args.render:
        render_preview(exported[0], os.path.abspath(args.render))


if __name__ == "__main__":
    main()
