#!/usr/bin/env python3
"""The comparison table of docs/rivals.md (issue 31): `pnp-sketch analyze`
on Figure 10's polygon and on three random polygons, for every scheme and
average.

Usage: scripts/rivals_table.py PATH/TO/pnp-sketch > table.md
The random polygons are written to docs/rivals/random-SEED.json (Python's
seeded `random`: star-shaped 8-gons, radii 0.5-1.5, naive normals)."""
import json, math, random, subprocess, sys

BIN = sys.argv[1]
NC = "normal-consistent"
SCHEMES = [("mlr", 3, None), ("mlr", 3, NC), ("m4pt", None, None), ("m4pt", None, NC),
           ("ds4pt", None, None), ("conic", None, None), ("yang-lr", 3, None),
           ("yang-4pt", None, None), ("llr", 3, None), ("l4pt", None, None)]


def random_polygon(seed):
    rng = random.Random(seed)
    n = 8
    pts = []
    for i in range(n):
        t = (i + rng.uniform(-0.3, 0.3)) / n * 2 * math.pi
        r = rng.uniform(0.5, 1.5)
        pts.append([round(10 * r * math.cos(t), 3), round(10 * r * math.sin(t), 3)])
    path = f"docs/rivals/random-{seed}.json"
    doc = {"version": 1, "curves": [{"name": f"random star 8-gon, seed {seed}",
                                      "closed": True, "scheme": "m4pt", "levels": 6,
                                      "points": pts}]}
    with open(path, "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    return path


def row(path, scheme, m, average):
    args = [BIN, "analyze", path, "--scheme", scheme, "--levels", "6", "--format", "json"]
    if m is not None:
        args += ["--m", str(m)]
    if average is not None:
        args += ["--average", average]
    out = subprocess.run(args, capture_output=True, text=True)
    name = scheme + (f" m={m}" if m is not None else "") + (f", {average}" if average else "")
    if out.returncode != 0:
        return f"| {name} | error: {out.stderr.strip()} | | | | |"
    s = json.loads(out.stdout)["curves"][0]["summary"]
    rate = s.get("smoothness_mean_rate")
    rate = "" if rate is None else f" ({rate:+.2f})"
    return (f"| {name} | {s['bending_energy']:.4g} | {s['max_abs_curvature']:.4g} | "
            f"{s['self_intersections']} | {s['max_abs_normal_deviation']:.3f} | "
            f"{s['smoothness']}{rate} |")


for path, title in [("assets/figure10-m4pt.json", "Figure 10's polygon")] + [
        (random_polygon(seed), f"random star 8-gon, seed {seed}") for seed in (1, 2, 3)]:
    print(f"\n**{title}** (`{path}`, naive normals, 6 levels)\n")
    print("| scheme | bending energy | max \\|κ\\| | crossings | max \\|δ\\| (rad) | smoothness (rate) |")
    print("|---|---|---|---|---|---|")
    for scheme, m, average in SCHEMES:
        print(row(path, scheme, m, average))
