#!/usr/bin/env python3
"""3D image to tetrahedra, side by side in one run: `amesh volume` (a fresh process, reading the file
included) and pygalmesh (CGAL Mesh_3 from Python, python3-pygalmesh: generate_from_inr, which reads
the file itself) with the same criteria, both measured by the same code (amesh.volume_fidelity:
per label the voxels' volume against the mesh's and the Dice overlap at every voxel centre), then
`amesh refine --boundary keep` to a minimum dihedral angle of 30 degrees on amesh's result.

  PYTHONPATH=build/release/python python3 bench/bench_volume.py [VOLUME] [--amesh build/release/cli/amesh]
      [--facet-size 6 --facet-distance 4 --cell-size 8 --radius-edge 3 --facet-angle 30] [--runs 3]

The default volume is ../shared/data/volumes/liver.inr.gz with the criteria of CGAL's mesh_3D_image
example. Mesh_3's optimisers stop on time limits, so a loaded machine changes both sides' results:
compare within one run. (Debian's pygalmesh cannot read .inr.gz: it is given a decompressed copy.)
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import amesh


def quality(mesh):
    e = amesh.evaluate(mesh)
    return float(np.min(e["min_angle"])), float(np.max(e["max_angle"])), float(np.min(e["shape"]))


def relabel_by_overlap(mesh, path):
    """pygalmesh's .mesh output numbers the subdomains 1, 2, 3, ...: each region gets back the label
    that most of its cells' centres lie in."""
    info = amesh.volume_info(path)
    labels, _ = amesh.read_volume(path)
    spacing = np.asarray(info["spacing"])
    origin = np.asarray(info["origin"])
    points = np.asarray(mesh.points)
    cells = np.asarray(mesh.cells)
    centres = points[cells].mean(axis=1)
    ijk = np.clip(np.rint((centres - origin) / spacing).astype(np.int64), 0, np.asarray(info["dims"]) - 1)
    found = labels[ijk[:, 2], ijk[:, 1], ijk[:, 0]]
    regions = np.asarray(mesh.regions)
    mapped = regions.copy()
    for r in np.unique(regions):
        values, counts = np.unique(found[regions == r], return_counts=True)
        mapped[regions == r] = values[np.argmax(counts)]
    return amesh.Mesh(points, cells, regions=mapped)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("volume", nargs="?", default=os.path.join(here, "..", "..", "shared", "data", "volumes",
                                                                  "liver.inr.gz"))
    parser.add_argument("--amesh", default=os.path.join(here, "..", "build", "release", "cli", "amesh"))
    parser.add_argument("--facet-angle", type=float, default=30.0)
    parser.add_argument("--facet-size", type=float, default=6.0)
    parser.add_argument("--facet-distance", type=float, default=4.0)
    parser.add_argument("--cell-size", type=float, default=8.0)
    parser.add_argument("--radius-edge", type=float, default=3.0)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--methods", default="cgal,thesis,conforming",
                        help="amesh's methods to run (thesis and conforming take no Mesh_3 criteria)")
    a = parser.parse_args()
    try:
        import pygalmesh
    except ImportError:
        pygalmesh = None
        print("pygalmesh is not installed (apt-get install python3-pygalmesh): amesh alone", file=sys.stderr)

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "amesh.vtu")
        # Debian's pygalmesh reads INRIMAGE through CGAL's ImageIO built without zlib: it gets a
        # decompressed copy (amesh reads the .gz itself).
        peer_input = a.volume
        if a.volume.endswith(".gz"):
            import gzip
            import shutil
            peer_input = os.path.join(tmp, os.path.basename(a.volume)[:-3])
            with gzip.open(a.volume, "rb") as src, open(peer_input, "wb") as dst:
                shutil.copyfileobj(src, dst)
        for run in range(a.runs):
            # amesh's default (Mesh_3, then its refinement to 20 degrees with the interfaces kept),
            # to 30 degrees, and with Mesh_3's own optimisers as pygalmesh runs them.
            methods = a.methods.split(",")
            criteria = ["--facet-angle", str(a.facet_angle), "--facet-size", str(a.facet_size), "--facet-distance",
                        str(a.facet_distance), "--cell-size", str(a.cell_size), "--radius-edge", str(a.radius_edge)]
            variants = []
            if "cgal" in methods:
                variants += [("amesh volume (default: refined to 20 deg)", criteria),
                             ("amesh volume --min-dihedral 30", criteria + ["--min-dihedral", "30"]),
                             ("amesh volume --min-dihedral 0 (Mesh_3's perturb + exude)",
                              criteria + ["--min-dihedral", "0"])]
            if "thesis" in methods:
                variants.append(("amesh volume --method thesis", ["--method", "thesis"]))
            if "conforming" in methods:
                variants.append(("amesh volume --method conforming", ["--method", "conforming"]))
            for name, extra in variants:
                t = time.perf_counter()
                done = subprocess.run([a.amesh, "volume", a.volume, "-o", out, "--json", "--quiet", *extra],
                                      check=True, capture_output=True, text=True)
                seconds = time.perf_counter() - t
                report = json.loads(done.stdout)
                mesh = amesh.read(out)
                if "perturb" in name:
                    os.replace(out, os.path.join(tmp, "perturbed.vtu"))
                rows.append((name, seconds, mesh, report["labels"], report["seconds"], report["interface_distance"]))
            if pygalmesh is not None:
                t = time.perf_counter()
                peer = pygalmesh.generate_from_inr(peer_input, min_facet_angle=a.facet_angle,
                                                   max_radius_surface_delaunay_ball=a.facet_size,
                                                   max_facet_distance=a.facet_distance,
                                                   max_circumradius_edge_ratio=a.radius_edge,
                                                   max_cell_circumradius=a.cell_size, verbose=False)
                seconds = time.perf_counter() - t
                peer_mesh = relabel_by_overlap(amesh.from_meshio(peer), a.volume)
                fidelity = amesh.volume_fidelity(a.volume, peer_mesh)
                rows.append(("pygalmesh", seconds, peer_mesh, fidelity["labels"], {}, None))
        refined = os.path.join(tmp, "refined.vtu")
        perturbed = os.path.join(tmp, "perturbed.vtu")
        if not os.path.exists(perturbed):
            return report_rows(a, rows, None, 0, None)
        t = time.perf_counter()
        subprocess.run([a.amesh, "refine", perturbed, "-o", refined, "--boundary", "keep", "--measure", "min-dihedral",
                        "--below", "30", "--quiet"], check=True, capture_output=True, text=True)
        refine_seconds = time.perf_counter() - t
        refined_mesh = amesh.read(refined)
        refined_fidelity = amesh.volume_fidelity(a.volume, refined_mesh)
    report_rows(a, rows, refined_mesh, refine_seconds, refined_fidelity)


def report_rows(a, rows, refined_mesh, refine_seconds, refined_fidelity):
    print(f"{os.path.basename(a.volume)}: facet angle {a.facet_angle}, size {a.facet_size}, distance "
          f"{a.facet_distance}, radius-edge {a.radius_edge}, cell size {a.cell_size}; {a.runs} runs")
    for name in dict.fromkeys(r[0] for r in rows):
        mine = [r for r in rows if r[0] == name]
        secs = [r[1] for r in mine]
        mesh, labels = mine[-1][2], mine[-1][3]
        lo, hi, shape = quality(mesh)
        print(f"\n{name}: {statistics.median(secs):.2f} s median ({min(secs):.2f}..{max(secs):.2f}), "
              f"{len(mesh.points)} vertices, {len(mesh.cells)} tetrahedra, dihedral {lo:.2f}..{hi:.2f}, "
              f"min shape {shape:.3f}")
        if mine[-1][4]:
            print("  stages: " + ", ".join(f"{k} {v:.2f} s" for k, v in mine[-1][4].items()))
        if mine[-1][5]:
            d = mine[-1][5]
            print(f"  interfaces: {d['faces']} faces, distance to the voxel boundary mean {d['mean_voxels']:.2f}, "
                  f"max {d['max_voxels']:.2f}{'+' if d['beyond_radius'] else ''} voxels")
        for l in labels:
            print(f"  label {l['label']:>4}: volume {100 * l['relative_error']:+7.2f} %, Dice {l['dice']:.4f}")
    if refined_mesh is None:
        return
    lo, hi, shape = quality(refined_mesh)
    print(f"\namesh refine --boundary keep --below 30 (min dihedral) on the last (perturb + exude) mesh: {refine_seconds:.2f} s, "
          f"{len(refined_mesh.cells)} tetrahedra, dihedral {lo:.2f}..{hi:.2f}, min shape {shape:.3f}")
    for l in refined_fidelity["labels"]:
        print(f"  label {l['label']:>4}: volume {100 * l['relative_error']:+7.2f} %, Dice {l['dice']:.4f}")


if __name__ == "__main__":
    main()
