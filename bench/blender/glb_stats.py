#!/usr/bin/env python3
"""Reads a .glb and prints what bench/compare-blender.sh compares between Grotto's and Blender's
cave, as one JSON object: the cave mesh's bounds (world space, glTF Y-up, cm), vertex and
triangle counts, its topology after welding bit-identical positions, and the instance count.

The cave is the mesh with the most triangles; every other node with a mesh (or each
EXT_mesh_gpu_instancing instance) counts as an instance. Topology: the carved cave of a path
with k crossings is one closed surface of genus 2k + 1 (the passage's and the outer hull's
genus k each, joined by the two annular end caps), so its Euler characteristic is -4k and
`crossings` = (2 * components - 2 - euler) / 4; an uncarved crossing (walls left standing)
does not change the genus and is not counted. `non_manifold_or_open_edges` counts the edges
not shared by exactly two triangles once positions are welded: 0 for a closed 2-manifold cave.
A few such edges from slivers (a degenerate triangle on one edge adds one vertex, two edges
and one face) leave the Euler characteristic, and so the count, unchanged.

Plain Python 3, no numpy: usage `glb_stats.py FILE.glb`.
"""
import json
import math
import struct
import sys

COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
FORMATS = {5120: "b", 5121: "B", 5122: "h", 5123: "H", 5125: "I", 5126: "f"}


def read_glb(path):
    with open(path, "rb") as f:
        data = f.read()
    magic, _version, length = struct.unpack_from("<4sII", data, 0)
    if magic != b"glTF":
        raise SystemExit("%s: not a .glb file" % path)
    offset, doc, binary = 12, None, b""
    while offset < length:
        chunk_length, chunk_type = struct.unpack_from("<II", data, offset)
        chunk = data[offset + 8:offset + 8 + chunk_length]
        if chunk_type == 0x4E4F534A:
            doc = json.loads(chunk.decode("utf-8"))
        elif chunk_type == 0x004E4942:
            binary = chunk
        offset += 8 + chunk_length
    return doc, binary


def accessor(doc, binary, index):
    acc = doc["accessors"][index]
    view = doc["bufferViews"][acc["bufferView"]]
    width = COMPONENTS[acc["type"]]
    fmt = FORMATS[acc["componentType"]]
    size = struct.calcsize(fmt)
    stride = view.get("byteStride", width * size)
    start = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
    count = acc["count"]
    if stride == width * size:
        flat = struct.unpack_from("<%d%s" % (count * width, fmt), binary, start)
        return [flat[i:i + width] for i in range(0, len(flat), width)] if width > 1 else list(flat)
    return [struct.unpack_from("<%d%s" % (width, fmt), binary, start + i * stride)
            for i in range(count)]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def local_matrix(node):
    if "matrix" in node:
        m = node["matrix"]  # column-major
        return [[m[c * 4 + r] for c in range(4)] for r in range(4)]
    tx, ty, tz = node.get("translation", (0, 0, 0))
    x, y, z, w = node.get("rotation", (0, 0, 0, 1))
    sx, sy, sz = node.get("scale", (1, 1, 1))
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return [[r[0][0] * sx, r[0][1] * sy, r[0][2] * sz, tx],
            [r[1][0] * sx, r[1][1] * sy, r[1][2] * sz, ty],
            [r[2][0] * sx, r[2][1] * sy, r[2][2] * sz, tz], [0, 0, 0, 1]]


def mesh_nodes(doc):
    """(node, world matrix) for every node with a mesh, through the scene hierarchy."""
    identity = [[1 if i == j else 0 for j in range(4)] for i in range(4)]
    out = []
    scene = doc.get("scenes", [{}])[doc.get("scene", 0)]
    stack = [(i, identity) for i in scene.get("nodes", range(len(doc.get("nodes", []))))]
    while stack:
        index, parent = stack.pop()
        node = doc["nodes"][index]
        world = matmul(parent, local_matrix(node))
        if "mesh" in node:
            out.append((node, world))
        stack.extend((c, world) for c in node.get("children", []))
    return out


def triangles_of(doc, binary, mesh):
    """Positions and triangle index triples of all of a mesh's triangle primitives, joined."""
    positions, triangles = [], []
    for prim in mesh["primitives"]:
        if prim.get("mode", 4) != 4:
            continue
        base = len(positions)
        pos = accessor(doc, binary, prim["attributes"]["POSITION"])
        idx = accessor(doc, binary, prim["indices"]) if "indices" in prim else range(len(pos))
        positions.extend(pos)
        triangles.extend((base + idx[i], base + idx[i + 1], base + idx[i + 2])
                         for i in range(0, len(idx) - 2, 3))
    return positions, triangles


def crossings(components, euler):
    """Carved crossings from the Euler characteristic (see the module comment); a fraction
    means the surface is not the expected one."""
    value = (2 * components - 2 - euler) / 4.0
    return int(value) if value == int(value) else value


def topology(positions, triangles):
    weld = {}
    ids = [weld.setdefault(tuple(p), len(weld)) for p in positions]
    parent = list(range(len(weld)))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    edges = {}
    faces = 0
    for t in triangles:
        a, b, c = ids[t[0]], ids[t[1]], ids[t[2]]
        if a == b or b == c or a == c:
            continue
        faces += 1
        for u, v in ((a, b), (b, c), (c, a)):
            key = (u, v) if u < v else (v, u)
            edges[key] = edges.get(key, 0) + 1
            ru, rv = find(u), find(v)
            if ru != rv:
                parent[ru] = rv
    used = {i for t in triangles for i in (ids[t[0]], ids[t[1]], ids[t[2]])}
    components = len({find(i) for i in used})
    euler = len(used) - len(edges) + faces
    open_edges = sum(1 for n in edges.values() if n != 2)
    return {"welded_vertices": len(used), "components": components, "euler": euler,
            "non_manifold_or_open_edges": open_edges,
            "crossings": crossings(components, euler)}


def stats(path):
    doc, binary = read_glb(path)
    nodes = mesh_nodes(doc)
    if not nodes:
        raise SystemExit("%s: no mesh node" % path)
    sizes = {}
    for node, _ in nodes:
        m = node["mesh"]
        if m not in sizes:
            sizes[m] = sum(doc["accessors"][p["indices"]]["count"] // 3
                           for p in doc["meshes"][m]["primitives"] if "indices" in p)
    cave = max(sizes, key=lambda m: sizes[m])
    cave_nodes = [(n, w) for n, w in nodes if n["mesh"] == cave]
    node, world = cave_nodes[0]
    positions, triangles = triangles_of(doc, binary, doc["meshes"][cave])
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for p in positions:
        for r in range(3):
            v = world[r][0] * p[0] + world[r][1] * p[1] + world[r][2] * p[2] + world[r][3]
            lo[r], hi[r] = min(lo[r], v), max(hi[r], v)
    per_mesh = {}
    for n, _ in nodes:
        if n is node:
            continue
        gpu = n.get("extensions", {}).get("EXT_mesh_gpu_instancing")
        count = doc["accessors"][next(iter(gpu["attributes"].values()))]["count"] if gpu else 1
        name = doc["meshes"][n["mesh"]].get("name", str(n["mesh"]))
        per_mesh[name] = per_mesh.get(name, 0) + count
    instances = sum(per_mesh.values())
    out = {"file": path, "cave_mesh": doc["meshes"][cave].get("name", str(cave)),
           "vertices": len(positions), "triangles": len(triangles),
           "bounds_min": [round(v, 1) for v in lo], "bounds_max": [round(v, 1) for v in hi],
           "size": [round(h - l, 1) for l, h in zip(lo, hi)], "instances": instances,
           "instance_meshes": len(sizes) - 1, "instances_per_mesh": per_mesh}
    out.update(topology(positions, triangles))
    return out


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit("usage: glb_stats.py FILE.glb")
    print(json.dumps(stats(sys.argv[1]), sort_keys=True))
