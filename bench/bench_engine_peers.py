#!/usr/bin/env python3
"""The netgen and gmsh engines (3D and 2D) against their own libraries' Python interfaces, in one run.

For each case the same closed surface is meshed with the same size by
  - the library itself from Python (python3-netgen: netgen.meshing.Mesh.GenerateVolumeMesh;
    python3-gmsh: a discrete surface, a volume, gmsh.model.mesh.generate(3)), in process, and
  - amesh.remesh(engine=...) (the engine in the worker process, kept from the warm-up run: the
    request packed, the surface checked and turned outward, the mesh packed back and validated).
Both start from the surface in memory (its points in the order the triangles use them, which is how
amesh hands it on) and end with the tetrahedra in memory; the median of
--repeat runs is printed with the overhead (ours / the library's - 1).
In 2D the input is a generated disc with three round holes (straight segments): the libraries get
it as Gmsh's plane surface of lines and Netgen's SplineGeometry of lines; ours as a PSLG through
amesh.mesh(engine="gmsh2d" / "netgen2d"), which also finds the domain's pieces and loops.

  PYTHONPATH=build/release/python bench/bench_engine_peers.py [--repeat 5] [--surface FILE]
"""
import argparse
import os
import statistics
import sys
import time

import numpy as np

import amesh

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.environ.get("AMESH_SHARED_DATA", os.path.join(HERE, "..", "..", "shared", "data"))


class QuietStdout:
    """Netgen's Python module prints its progress to standard output: sent to /dev/null."""

    def __enter__(self):
        sys.stdout.flush()
        self.saved = os.dup(1)
        null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(null, 1)
        os.close(null)

    def __exit__(self, *exc):
        os.dup2(self.saved, 1)
        os.close(self.saved)


def netgen_library(points, triangles, maxh):
    from netgen.csg import Pnt
    from netgen.meshing import Element2D, FaceDescriptor, Mesh, MeshingParameters, MeshPoint

    mesh = Mesh(dim=3)
    fd = mesh.Add(FaceDescriptor(surfnr=1, domin=1, domout=0, bc=1))
    ids = [mesh.Add(MeshPoint(Pnt(*p))) for p in points]
    for t in triangles:
        mesh.Add(Element2D(fd, [ids[i] for i in t]))
    with QuietStdout():
        mesh.GenerateVolumeMesh(MeshingParameters(maxh=maxh))
    return len(mesh.Elements3D())


def gmsh_library(points, triangles, size, algorithm, threads):
    import gmsh

    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("bench")
        s = gmsh.model.addDiscreteEntity(2)
        gmsh.model.mesh.addNodes(2, s, list(range(1, len(points) + 1)), points.ravel().tolist())
        gmsh.model.mesh.addElementsByType(s, 2, [], (triangles + 1).ravel().tolist())
        loop = gmsh.model.geo.addSurfaceLoop([s])
        gmsh.model.geo.addVolume([loop])
        gmsh.model.geo.synchronize()
        gmsh.option.setNumber("Mesh.Algorithm3D", algorithm)
        gmsh.option.setNumber("General.NumThreads", threads)
        gmsh.option.setNumber("Mesh.MeshSizeMax", size)
        gmsh.model.mesh.generate(3)
        tags, _ = gmsh.model.mesh.getElementsByType(4)
        return len(tags)
    finally:
        gmsh.finalize()


def disc_with_holes(n=400):
    """A unit disc with three round holes: points (counter-clockwise outer circle of n segments,
    then each hole's circle of n / 4, counter-clockwise too) and the circles as index lists."""
    import math
    points, circles = [], []
    for cx, cy, r, k in ((0, 0, 1, n), (-0.4, 0, 0.2, n // 4), (0.35, 0.3, 0.15, n // 4), (0.3, -0.4, 0.2, n // 4)):
        first = len(points)
        points += [(cx + r * math.cos(2 * math.pi * i / k), cy + r * math.sin(2 * math.pi * i / k)) for i in range(k)]
        circles.append(list(range(first, first + k)))
    return np.asarray(points), circles


def gmsh_plane_library(points, circles, size):
    import gmsh

    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("bench2d")
        for i, (x, y) in enumerate(points):
            gmsh.model.geo.addPoint(x, y, 0, 0, i + 1)
        loops = []
        for c in circles:
            lines = [gmsh.model.geo.addLine(c[i] + 1, c[(i + 1) % len(c)] + 1) for i in range(len(c))]
            loops.append(gmsh.model.geo.addCurveLoop(lines))
        gmsh.model.geo.addPlaneSurface(loops)
        gmsh.model.geo.synchronize()
        gmsh.option.setNumber("Mesh.MeshSizeMax", size)
        gmsh.model.mesh.generate(2)
        tags, _ = gmsh.model.mesh.getElementsByType(2)
        return len(tags)
    finally:
        gmsh.finalize()


def netgen_plane_library(points, circles, maxh):
    from netgen.geom2d import SplineGeometry

    geo = SplineGeometry()
    ids = [geo.AppendPoint(float(x), float(y)) for x, y in points]
    for k, c in enumerate(circles):
        inside, outside = (1, 0) if k == 0 else (0, 1)  # (the holes' circles run counter-clockwise too)
        for i in range(len(c)):
            geo.Append(["line", ids[c[i]], ids[c[(i + 1) % len(c)]]], leftdomain=inside, rightdomain=outside)
    with QuietStdout():
        mesh = geo.GenerateMesh(maxh=maxh)
    return len(mesh.Elements2D())


def in_facet_order(points, triangles):
    """The surface with its points numbered in the order the triangles first use them, as the
    engines get it (amesh hands a library only the points its triangles use, in that order): the
    same input on both sides, hence the same mesh from Gmsh."""
    order, seen = [], {}
    for v in triangles.ravel():
        if v not in seen:
            seen[v] = len(order)
            order.append(v)
    renumber = np.full(len(points), -1, dtype=np.int64)
    renumber[order] = np.arange(len(order))
    return points[order], renumber[triangles]


def median_times(library, ours, repeat):
    """The median times of `repeat` runs of each side, interleaved (library, ours, library, ...) so
    that both see the same machine, after one untimed run of each (both warm: the library's module
    imported and its first call made; ours with its worker started and the engine's plugin open)."""
    library()
    ours()
    t_lib, t_ours, lib_result, our_result = [], [], None, None
    for _ in range(repeat):
        t = time.perf_counter()
        lib_result = library()
        t_lib.append(time.perf_counter() - t)
        t = time.perf_counter()
        our_result = ours()
        t_ours.append(time.perf_counter() - t)
    return statistics.median(t_lib), lib_result, statistics.median(t_ours), our_result


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--surface", default=os.path.join(SHARED, "meshes", "surface", "elephant.off"))
    args = ap.parse_args()
    surface = amesh.read(args.surface)
    points, triangles = in_facet_order(np.asarray(surface.points, dtype=float),
                                       np.asarray(surface.cells, dtype=np.int64))
    print(f"{os.path.basename(args.surface)}: {len(triangles)} triangles; median of {args.repeat} runs")
    print(f"{'case':34} {'library s':>10} {'cells':>9} {'amesh s':>9} {'cells':>9} {'overhead':>9}")
    # Sizes: edge lengths of regular tetrahedra of these volumes (what --max-volume becomes).
    for max_volume in (1e-6, 1e-7):
        h = (6 * 2 ** 0.5 * max_volume) ** (1 / 3)
        cases = [
            (f"netgen maxh {h:.4g}", lambda: netgen_library(points, triangles, h),
             lambda: amesh.remesh(surface, engine="netgen", options={"maxh": h})),
            (f"gmsh Delaunay size {h:.4g}", lambda: gmsh_library(points, triangles, h, 1, 1),
             lambda: amesh.remesh(surface, engine="gmsh", options={"size_max": h, "threads": 1})),
            (f"gmsh HXT 2 threads size {h:.4g}", lambda: gmsh_library(points, triangles, h, 10, 2),
             lambda: amesh.remesh(surface, engine="gmsh", options={"size_max": h, "algorithm": 10, "threads": 2})),
        ]
        for name, library, ours in cases:
            t_lib, cells_lib, t_ours, (mesh, _) = median_times(library, ours, args.repeat)
            print(f"{name:34} {t_lib:10.3f} {cells_lib:9d} {t_ours:9.3f} {mesh.cell_count:9d} "
                  f"{100 * (t_ours / t_lib - 1):+8.1f}%")
            sys.stdout.flush()
    points2, circles = disc_with_holes()
    segments = [(c[i], c[(i + 1) % len(c)]) for c in circles for i in range(len(c))]
    pslg = amesh.Plc(points2, np.asarray(segments), holes=np.asarray([(-0.4, 0), (0.35, 0.3), (0.3, -0.4)]))
    print(f"disc with three holes: {len(points2)} points, {len(segments)} segments")
    for h in (0.01, 0.004):
        cases = [
            (f"netgen2d maxh {h:g}", lambda: netgen_plane_library(points2, circles, h),
             lambda: amesh.mesh(pslg, engine="netgen2d", options={"maxh": h})),
            (f"gmsh2d size {h:g}", lambda: gmsh_plane_library(points2, circles, h),
             lambda: amesh.mesh(pslg, engine="gmsh2d", options={"size_max": h})),
        ]
        for name, library, ours in cases:
            t_lib, cells_lib, t_ours, (mesh, _) = median_times(library, ours, args.repeat)
            print(f"{name:34} {t_lib:10.3f} {cells_lib:9d} {t_ours:9.3f} {mesh.cell_count:9d} "
                  f"{100 * (t_ours / t_lib - 1):+8.1f}%")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
