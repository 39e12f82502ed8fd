#!/usr/bin/env python3
"""Batch work with the amesh module on Dask: one table from many tasks.

  batch.py images DIR OUT [--thresholds 4,8] [--min-angle A]   images -> meshes + reports
  batch.py quality DIR [--measure shape]                       a quality row per mesh file
  batch.py volumes DIR OUT [--method cgal|thesis] [--min-dihedral DEG] [--facet-distance D]
                                                                3D images -> meshes + per-label rows

Where the tasks run:
  (default)            a dask.distributed.LocalCluster on this machine (--workers N)
  --scheduler ADDRESS  a running Dask cluster (e.g. tcp://head:8786); the workers need the amesh
                       module and the files at the same paths (a shared file system)
  --shard I/N          no Dask: only every N-th task starting at I (0-based), e.g. one task of a
                       Slurm job array: --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT;
                       concatenate the shards' tables afterwards
The table (CSV, one row per task, sorted) goes to --table FILE or standard output.
"""
import argparse
import csv
import io
import json
import os
import sys

VOLUME_SUFFIXES = (".inr", ".inr.gz", ".nii", ".nii.gz", ".mha", ".mhd", ".nrrd", ".nhdr")
IMAGE_EXTENSIONS = {".png", ".gif", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp", ".pgm", ".ppm"}


def mesh_one_image(task):
    """Meshes one image at one threshold; writes the mesh and its report; returns a table row."""
    import amesh

    path, threshold, min_angle, out_dir = task
    mesh, report = amesh.mesh_image(path, threshold=threshold, min_angle=min_angle)
    stem = f"{os.path.splitext(os.path.basename(path))[0]}-t{threshold:g}"
    amesh.write(mesh, os.path.join(out_dir, stem + ".vtu"))
    with open(os.path.join(out_dir, stem + ".json"), "w") as f:
        json.dump(report, f, indent=1, default=lambda o: o.tolist())  # numpy arrays as lists
    return {
        "image": os.path.basename(path),
        "threshold": threshold,
        "width": report["width"],
        "height": report["height"],
        "vertices": report["vertices"],
        "triangles": report["triangles"],
        "psnr_db": round(report["psnr_db"], 4),
        "min_angle": round(report["min_angle"], 4),
        "seconds": round(sum(report["seconds"].values()), 4),
        "worker": os.getpid(),
    }


def mesh_one_volume(task):
    """Meshes one 3D image (labels as regions); writes the mesh and its report; returns one row per
    label (its volume error and Dice)."""
    import amesh

    path, method, min_dihedral, facet_distance, out_dir = task
    options = {"facet_distance": facet_distance} if method == "cgal" else {}
    mesh, report = amesh.mesh_volume(path, method=method, min_dihedral=min_dihedral, **options)
    name = os.path.basename(path)
    stem = name.split(".")[0]
    amesh.write(mesh, os.path.join(out_dir, stem + ".vtu"))
    with open(os.path.join(out_dir, stem + ".json"), "w") as f:
        json.dump(report, f, indent=1)
    return [{"volume": name, "label": label["label"], "voxels": label["voxels"],
             "volume_error": round(label["relative_error"], 6), "dice": round(label["dice"], 6),
             "cells": report["cells"], "seconds": round(sum(report["seconds"].values()), 4), "worker": os.getpid()}
            for label in report["labels"]]


def quality_of_one_mesh(task):
    """The quality summary and class counts of one mesh file as a table row."""
    import amesh

    path, measure = task
    mesh = amesh.read(path)
    summary = amesh.quality_summary(mesh, measure)
    counts = amesh.evaluate(mesh)["counts"]
    row = {"mesh": os.path.basename(path), "cells": mesh.cell_count, "vertices": mesh.vertex_count,
           "measure": measure, "worst": summary["worst"], "mean": summary["mean"], "worker": os.getpid()}
    row.update({f"class_{name}": n for name, n in counts.items()})
    return row


def tasks_for(args):
    files = sorted(os.path.join(args.dir, f) for f in os.listdir(args.dir))
    if args.kind == "volumes":
        volumes = [f for f in files if f.lower().endswith(VOLUME_SUFFIXES)]
        return mesh_one_volume, [(f, args.method, args.min_dihedral, args.facet_distance, args.out) for f in volumes]
    if args.kind == "images":
        images = [f for f in files if os.path.splitext(f)[1].lower() in IMAGE_EXTENSIONS]
        thresholds = [float(t) for t in args.thresholds.split(",")]
        return mesh_one_image, [(f, t, args.min_angle, args.out) for f in images for t in thresholds]
    import amesh

    extensions = {f["extension"] for f in amesh.formats()} - {".poly"}
    meshes = [f for f in files if os.path.splitext(f)[1].lower() in extensions]
    return quality_of_one_mesh, [(f, args.measure) for f in meshes]


def run(args):
    work, tasks = tasks_for(args)
    if not tasks:
        raise SystemExit(f"batch.py: nothing to do in {args.dir}")
    if args.kind in ("images", "volumes"):
        os.makedirs(args.out, exist_ok=True)
    if args.shard:
        index, count = (int(x) for x in args.shard.split("/"))
        if not 0 <= index < count:
            raise SystemExit(f"batch.py: --shard {args.shard}: need 0 <= I < N")
        return flatten([work(t) for t in tasks[index::count]])
    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        client, cluster = Client(args.scheduler), None
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        futures = client.map(work, tasks, pure=False)
        return flatten(client.gather(futures))
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def flatten(results):
    """Tasks return a row or a list of rows (a volume: one per label)."""
    rows = []
    for r in results:
        rows.extend(r if isinstance(r, list) else [r])
    return rows


def table(rows):
    ordered = sorted(rows, key=lambda r: (r.get("image", r.get("mesh", r.get("volume"))), r.get("threshold", 0),
                                          r.get("label", 0)))
    out = io.StringIO()
    fields = list(dict.fromkeys(k for r in rows for k in r))
    writer = csv.DictWriter(out, fieldnames=fields)
    writer.writeheader()
    writer.writerows(ordered)
    return out.getvalue()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="kind", required=True)
    images = sub.add_parser("images", help="mesh every image of DIR into OUT")
    images.add_argument("dir")
    images.add_argument("out")
    images.add_argument("--thresholds", default="4", help="comma-separated threshold percentages (a sweep)")
    images.add_argument("--min-angle", type=float, default=0.0)
    quality = sub.add_parser("quality", help="a quality row for every mesh file of DIR")
    quality.add_argument("dir")
    quality.add_argument("--measure", default="shape")
    volumes = sub.add_parser("volumes", help="mesh every 3D image of DIR into OUT")
    volumes.add_argument("dir")
    volumes.add_argument("out")
    volumes.add_argument("--method", choices=("cgal", "thesis"), default="cgal")
    volumes.add_argument("--min-dihedral", type=float, default=None, help="default: 20 after cgal, none after thesis")
    volumes.add_argument("--facet-distance", type=float, default=0.0, help="0: two voxels")
    for p in (images, quality, volumes):
        where = p.add_mutually_exclusive_group()
        where.add_argument("--scheduler", help="address of a running Dask scheduler")
        where.add_argument("--shard", help="I/N: run only this shard of the tasks, without Dask")
        p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
        p.add_argument("--table", help="write the CSV table here (default: standard output)")
    args = parser.parse_args(argv)
    text = table(run(args))
    if args.table:
        with open(args.table, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
