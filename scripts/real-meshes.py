#!/usr/bin/env python3
"""Writes the two meshes of docs/results.md's "Real meshes" table into a folder (default
out/real-meshes): torus.obj, a torus of 64 x 32 quads with its analytic vertex normals, and
scan.stl, a bumpy sphere of 40 x 20 quads whose every triangle is split into three at a
point 1e-4, 1e-3 or 0.02 of the way from a point of one edge to the opposite vertex, as old
scanners' exporters left them (most triangles are slivers). Deterministic (seeded).
The bench crate builds the same kinds of mesh in code (crates/linesample-bench/src/meshes.rs)."""
import math
import os
import random
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "out/real-meshes"
os.makedirs(out, exist_ok=True)

# The torus: major radius 1, tube 0.35, about z.
M, N, R, r = 64, 32, 1.0, 0.35
with open(os.path.join(out, "torus.obj"), "w") as f:
    normals = []
    for a in range(M):
        u = 2 * math.pi * a / M
        for b in range(N):
            w = 2 * math.pi * b / N
            n = (math.cos(w) * math.cos(u), math.cos(w) * math.sin(u), math.sin(w))
            normals.append(n)
            f.write("v %f %f %f\n" % (R * math.cos(u) + r * n[0], R * math.sin(u) + r * n[1], r * n[2]))
    for n in normals:
        f.write("vn %f %f %f\n" % n)
    idx = lambda a, b: (a % M) * N + (b % N) + 1
    for a in range(M):
        for b in range(N):
            q = [idx(a, b), idx(a + 1, b), idx(a + 1, b + 1), idx(a, b + 1)]
            for t in ([0, 1, 2], [0, 2, 3]):
                f.write("f " + " ".join("%d//%d" % (q[k], q[k]) for k in t) + "\n")

# The scanned sphere.
random.seed(7)
M, N = 40, 20


def point(a, b):
    u, v = 2 * math.pi * a / M, math.pi * b / N
    rr = 1 + 0.05 * math.sin(5 * u) * math.sin(3 * v)
    return (rr * math.sin(v) * math.cos(u), rr * math.cos(v), rr * math.sin(v) * math.sin(u))


tris = []
for a in range(M):
    for b in range(N):
        p = [point(a, b), point(a + 1, b), point(a + 1, b + 1), point(a, b + 1)]
        for t in ([0, 1, 2], [0, 2, 3]):
            A, B, C = [p[k] for k in t]
            s = random.uniform(0.2, 0.8)
            e = random.choice([1e-3, 1e-4, 2e-2])
            m = [A[i] + (B[i] - A[i]) * s for i in range(3)]
            q = tuple(m[i] + (C[i] - m[i]) * e for i in range(3))
            tris += [(A, B, q), (B, C, q), (C, A, q)]
with open(os.path.join(out, "scan.stl"), "w") as f:
    f.write("solid scan\n")
    for tri in tris:
        f.write(" facet normal 0 0 0\n  outer loop\n")
        for v in tri:
            f.write("   vertex %.7f %.7f %.7f\n" % tuple(v))
        f.write("  endloop\n endfacet\n")
    f.write("endsolid scan\n")
print("wrote %s/torus.obj (%d triangles) and %s/scan.stl (%d triangles)" % (out, 2 * 64 * 32, out, len(tris)))
