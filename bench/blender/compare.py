#!/usr/bin/env python3
"""Grotto beside Blender 3.4 Geometry Nodes on issue 14's looping cave (docs/benchmarks.md,
"Grotto beside Blender"). Run it as bench/compare-blender.sh from the repository root.

For each N: writes the Grotto graph (graphs/looping-128.json with scripts/make-example-graphs.py's
looping_points(N) as its Spline points), then runs, alternately and R times each,
  - `grotto eval GRAPH -o out.glb --quiet` as a whole process, and
  - `blender -b --factory-startup -P bench/blender/looping_cave.py -- --graph GRAPH -o out.glb`,
    which builds the same cave as a node tree and prints its own tree + export time.
Prints Markdown tables: the wall times (min-max; Grotto's with its median) and the ratio
Blender / Grotto of each side-by-side pair (min-max and median), then the two caves' bounds,
triangles, crossings and instances, with the load average. Exits 1 if a run fails or the two
caves are not the same cave, 2 on bad usage or a missing program.
"""
import argparse
import importlib.util
import json
import os
import resource
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SIZE_TOLERANCE = 0.03      # bounding-box extents may differ by this fraction
TRIANGLE_TOLERANCE = 0.25  # triangle counts may differ by this fraction


def load_module(name, path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def fail(message, code=1):
    print("compare-blender: error: " + message, file=sys.stderr)
    sys.exit(code)


def parse_args():
    p = argparse.ArgumentParser(prog="bench/compare-blender.sh", description=__doc__.split("\n")[0])
    p.add_argument("--grotto", default="build/cli/grotto", help="grotto binary (default %(default)s)")
    p.add_argument("--blender", default="blender", help="blender binary (default %(default)s)")
    p.add_argument("--counts", type=int, nargs="+", default=[8, 32, 128], metavar="N",
                   help="control point counts, multiples of 8 (default 8 32 128)")
    p.add_argument("--with-512", action="store_true", help="also N = 512 (Blender takes minutes)")
    p.add_argument("-r", "--repeat", type=int, default=3, help="runs of each program per N")
    p.add_argument("--nice", type=int, default=0,
                   help="run both programs under `nice -n NICE` (a shared machine)")
    p.add_argument("--out", default="out/compare-blender", help="graphs and .glb files go here")
    p.add_argument("--settle", type=float, default=5.0, metavar="S",
                   help="before each timed run, flush written files and wait up to S seconds "
                        "for a quarter second with the CPUs at least 90%% idle (0: no wait; "
                        "default %(default)s)")
    args = p.parse_args()
    if args.with_512 and 512 not in args.counts:
        args.counts.append(512)
    if args.repeat < 1 or any(n < 8 or n % 8 for n in args.counts):
        fail("--repeat must be >= 1 and every N a multiple of 8 (N/8 loops)", 2)
    return args


def find_programs(args):
    blender = shutil.which(args.blender)
    if blender is None:
        fail("blender not found (%r). Install Blender 3.4 (Debian 12: `apt-get install -y blender "
             "python3-numpy`; the glTF exporter needs numpy) or pass --blender PATH." % args.blender,
             2)
    grotto = shutil.which(args.grotto) or (args.grotto if os.access(args.grotto, os.X_OK) else None)
    if grotto is None:
        fail("grotto not found at %r; build it (scripts/build.sh) or pass --grotto PATH."
             % args.grotto, 2)
    version = subprocess.run([blender, "--version"], capture_output=True, text=True,
                             env=blender_env(blender)).stdout
    version = version.splitlines()[0] if version else "unknown version"
    if "3.4" not in version:
        print("compare-blender: warning: %s, not 3.4 (issue 14 measured 3.4)" % version,
              file=sys.stderr)
    return os.path.abspath(grotto), blender, version


def write_graph(n, out_dir):
    """graphs/looping-128.json with the Spline's points for N; N = 128 gives the shipped cave."""
    examples = load_module("make_example_graphs", os.path.join(REPO, "scripts",
                                                                "make-example-graphs.py"))
    with open(os.path.join(REPO, "graphs", "looping-128.json")) as f:
        doc = json.load(f)
    doc["nodes"]["spline"]["params"]["points"] = [
        {"position": [float(c) for c in p], "radius_scale": 1.0}
        for p in examples.looping_points(n)]
    path = os.path.join(out_dir, "looping-%d.json" % n)
    with open(path, "w") as f:
        f.write(json.dumps(doc, indent=2, sort_keys=True) + "\n")
    return path


def blender_env(blender):
    """The environment for Blender. A system Blender's embedded Python finds its prefix from the
    first python3 on PATH; with a pyenv or venv python3 first it loses the system packages (the
    glTF exporter's numpy). Blender's own folder first (/usr/bin for Debian's package) keeps
    the python3 it was built against; a Blender with its Python bundled is not affected."""
    env = dict(os.environ)
    env["PATH"] = os.path.dirname(blender) + os.pathsep + env.get("PATH", "")
    return env


def cpu_ticks():
    """(idle, total) jiffies over all CPUs, from /proc/stat; None where there is none."""
    try:
        with open("/proc/stat") as f:
            fields = [int(x) for x in f.readline().split()[1:]]
    except (OSError, ValueError):
        return None
    return fields[3] + (fields[4] if len(fields) > 4 else 0), sum(fields)


def settle(seconds):
    """Waits, up to `seconds`, until the machine has been quiet for a quarter second: the
    previous program's exit leaves work behind (its dirty pages written back, its memory freed)
    that would otherwise land in the next program's time, whichever program that is."""
    if seconds <= 0:
        return
    os.sync()
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        first = cpu_ticks()
        time.sleep(0.25)
        second = cpu_ticks()
        if first is None or second is None:
            return
        busy_total = second[1] - first[1]
        if busy_total > 0 and (second[0] - first[0]) / busy_total >= 0.9:
            return


def timed(command, env=None, settle_s=0.0):
    """Runs a whole process, on a settled machine: (wall s, child CPU s, stdout). Fails on a
    non-zero exit."""
    settle(settle_s)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    run = subprocess.run(command, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if run.returncode != 0:
        tail = "\n".join((run.stdout + run.stderr).splitlines()[-15:])
        fail("%s exited with %d:\n%s" % (" ".join(command), run.returncode, tail))
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, run.stdout


def blender_timing(stdout):
    for line in stdout.splitlines():
        if line.startswith("BLENDER_BENCH "):
            return json.loads(line[len("BLENDER_BENCH "):])
    fail("looping_cave.py printed no BLENDER_BENCH line")


def span(values, fmt="%.2f"):
    lo, hi = min(values), max(values)
    return fmt % lo if fmt % lo == fmt % hi else (fmt % lo) + "–" + (fmt % hi)


def median(values):
    ordered = sorted(values)
    mid = len(ordered) // 2
    return ordered[mid] if len(ordered) % 2 else (ordered[mid - 1] + ordered[mid]) / 2


def spread(values, fmt, unit):
    """min–max, and the median when there are 3 runs or more: "37–50 ms, median 47 ms"."""
    text = span(values, fmt) + unit
    return text + (", median " + fmt % median(values) + unit if len(values) >= 3 else "")


def seconds_or_ms(values):
    """Wall times as spread() in s, or in ms when all are under a second (N = 8's 0.04-0.05 s
    says little)."""
    if max(values) < 1.0:
        return spread([1000 * v for v in values], "%.0f", " ms")
    return spread(values, "%.2f", " s")


def load_text():
    return "%.2f / %.2f / %.2f" % os.getloadavg()


def main():
    args = parse_args()
    grotto, blender, version = find_programs(args)
    os.makedirs(args.out, exist_ok=True)
    stats = load_module("glb_stats", os.path.join(HERE, "glb_stats.py"))
    script = os.path.join(HERE, "looping_cave.py")
    prefix = ["nice", "-n", str(args.nice)] if args.nice else []
    load_before = load_text()
    rows, caves = [], []
    env = blender_env(blender)
    for n in args.counts:
        graph = write_graph(n, args.out)
        g_glb = os.path.join(args.out, "grotto-%d.glb" % n)
        b_glb = os.path.join(args.out, "blender-%d.glb" % n)
        g_cmd = prefix + [grotto, "eval", graph, "-o", g_glb, "--quiet"]
        b_cmd = prefix + [blender, "-b", "--factory-startup", "--python-exit-code", "1", "-P",
                          script, "--", "--graph", graph, "-o", b_glb]
        runs = []
        for r in range(args.repeat):
            g_wall, g_cpu, _ = timed(g_cmd, settle_s=args.settle)
            b_wall, b_cpu, out = timed(b_cmd, env, settle_s=args.settle)
            inner = blender_timing(out)
            runs.append({"grotto": g_wall, "grotto_cpu": g_cpu, "blender": inner["total_s"],
                         "blender_eval": inner["eval_s"], "blender_process": b_wall,
                         "blender_cpu": b_cpu})
            print("N=%d run %d: grotto %.3f s (cpu %.3f s), blender tree+export %.3f s "
                  "(tree %.3f s), blender process %.3f s, blender cave edges not on 2 faces %s, "
                  "load %s" % (n, r + 1, g_wall, g_cpu, inner["total_s"], inner["eval_s"], b_wall,
                               inner.get("cave_edges_not_two_faces"), load_text()),
                  file=sys.stderr)
        rows.append((n, runs))
        caves.append((n, stats.stats(g_glb), stats.stats(b_glb)))
    load_after = load_text()

    settled = (", each run after the machine settled (up to %g s)" % args.settle
               if args.settle > 0 else "")
    print("Grotto beside %s, %d run(s) each, alternating%s; load average (1/5/15 min) %s at the "
          "start, %s at the end%s.\n" % (version, args.repeat, settled, load_before, load_after,
                                         ", both under nice -n %d" % args.nice if args.nice else ""))
    print("| N | Grotto `eval` process | Grotto CPU / wall | Blender tree + export "
          "| Blender process | Blender CPU / wall | ratio (tree + export / Grotto) |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for n, runs in rows:
        print("| %d | %s | %s | %s s | %s s | %s | %s |" % (
            n, seconds_or_ms([r["grotto"] for r in runs]),
            span([r["grotto_cpu"] / r["grotto"] for r in runs]),
            span([r["blender"] for r in runs]), span([r["blender_process"] for r in runs]),
            span([r["blender_cpu"] / r["blender_process"] for r in runs]),
            spread([r["blender"] / r["grotto"] for r in runs], "%.1f", "×")))

    print("\n| N | triangles Grotto / Blender | size (cm, glTF x y z) Grotto / Blender "
          "| largest size difference | crossings carved Grotto / Blender (expected) "
          "| edges not shared by 2 triangles Grotto / Blender | instances Grotto / Blender |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    problems = []
    for n, g, b in caves:
        diff = max(abs(a - c) / max(abs(a), 1.0) for a, c in zip(g["size"], b["size"]))
        print("| %d | %s / %s | %s / %s | %.1f %% | %s / %s (%d) | %d / %d | %d / %d |" % (
            n, format(g["triangles"], ","), format(b["triangles"], ","),
            " × ".join("%.0f" % v for v in g["size"]), " × ".join("%.0f" % v for v in b["size"]),
            100 * diff, g["crossings"], b["crossings"], n // 8,
            g["non_manifold_or_open_edges"], b["non_manifold_or_open_edges"],
            g["instances"], b["instances"]))
        if diff > SIZE_TOLERANCE:
            problems.append("N=%d: the bounds differ by %.1f %%" % (n, 100 * diff))
        if abs(g["triangles"] - b["triangles"]) > TRIANGLE_TOLERANCE * g["triangles"]:
            problems.append("N=%d: triangle counts %d and %d" % (n, g["triangles"], b["triangles"]))
        for name, cave in (("Grotto", g), ("Blender", b)):
            if cave["crossings"] != n // 8:
                problems.append("N=%d: %s's cave has %s crossings carved, not %d (euler %d)"
                                % (n, name, cave["crossings"], n // 8, cave["euler"]))
    if problems:
        fail("the two caves differ: " + "; ".join(problems))


if __name__ == "__main__":
    main()
