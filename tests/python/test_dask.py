"""The Dask batch example (python/examples/batch.py, issue 14.5) over the shared images on a
dask.distributed.LocalCluster, collected into one table; the Slurm-style shards give the same rows."""
import csv
import io
import os
import subprocess
import sys
import tempfile
import unittest

import amesh

SHARED = os.environ.get("AMESH_SHARED_DATA", "")
IMAGES = os.path.join(SHARED, "images")
EXAMPLE = os.environ["AMESH_BATCH_EXAMPLE"]


def batch(*args):
    done = subprocess.run([sys.executable, EXAMPLE, *args], capture_output=True, text=True, timeout=600)
    if done.returncode != 0:
        raise AssertionError(f"batch.py {' '.join(args)} failed: {done.stderr[-3000:]}")
    return list(csv.DictReader(io.StringIO(done.stdout)))


def results_only(rows):
    """The rows without where and how long each task ran."""
    return [{k: v for k, v in r.items() if k not in ("worker", "seconds")} for r in rows]


@unittest.skipUnless(os.path.isdir(IMAGES), "no shared images")
class DaskBatch(unittest.TestCase):
    def test_images_on_a_local_cluster_and_in_shards(self):
        with tempfile.TemporaryDirectory() as out:
            rows = batch("images", IMAGES, out, "--thresholds", "4,8", "--workers", "2")
            images = sorted(f for f in os.listdir(IMAGES) if f.lower().endswith((".png", ".gif")))
            self.assertEqual(len(rows), 2 * len(images))
            self.assertEqual(sorted({r["image"] for r in rows}), images)
            self.assertLessEqual(len({r["worker"] for r in rows}), 2)
            self.assertNotIn(str(os.getpid()), {r["worker"] for r in rows})  # ran elsewhere
            # Every task wrote its mesh and report, and the row is what the module says in-process.
            for r in rows:
                stem = f"{os.path.splitext(r['image'])[0]}-t{float(r['threshold']):g}"
                mesh = amesh.read(os.path.join(out, stem + ".vtu"))
                self.assertEqual(mesh.vertex_count, int(r["vertices"]))
                self.assertTrue(os.path.exists(os.path.join(out, stem + ".json")))
            brain = next(r for r in rows if r["image"] == "BrainT1Slice.png" and float(r["threshold"]) == 8)
            mesh, report = amesh.mesh_image(os.path.join(IMAGES, "BrainT1Slice.png"), threshold=8)
            self.assertEqual(int(brain["vertices"]), report["vertices"])
            self.assertAlmostEqual(float(brain["psnr_db"]), report["psnr_db"], places=3)
            # Two shards without Dask (a Slurm job array of two) give the same table.
            shards = []
            for i in range(2):
                shards += batch("images", IMAGES, out, "--thresholds", "4,8", "--shard", f"{i}/2")
            key = lambda r: (r["image"], r["threshold"])
            self.assertEqual(sorted(results_only(shards), key=key), sorted(results_only(rows), key=key))

    def test_quality_reports_over_meshes(self):
        meshes = os.path.join(SHARED, "meshes", "tet")
        rows = batch("quality", meshes, "--workers", "2")
        self.assertGreater(len(rows), 0)
        for r in rows:
            mesh = amesh.read(os.path.join(meshes, r["mesh"]))
            self.assertEqual(int(r["cells"]), mesh.cell_count)
            self.assertAlmostEqual(float(r["worst"]), amesh.quality_summary(mesh)["worst"], places=12)


class DaskVolumes(unittest.TestCase):
    """The volume mode: 3D images (here two MetaImage files made here) meshed on the cluster, one row
    per label, as amesh.mesh_volume gives them."""

    def test_volumes_on_a_local_cluster(self):
        import numpy as np

        with tempfile.TemporaryDirectory() as tmp:
            source = os.path.join(tmp, "in")
            out = os.path.join(tmp, "out")
            os.makedirs(source)
            z, y, x = np.mgrid[0:20, 0:20, 0:20]
            ball = np.where((x - 10) ** 2 + (y - 10) ** 2 + (z - 10) ** 2 < 40, 1, 0).astype(np.uint8)
            two = ball.copy()
            two[14:18, 3:17, 3:17] = 2
            for name, labels in (("ball.mha", ball), ("two.mha", two)):
                header = ("ObjectType = Image\nNDims = 3\nDimSize = 20 20 20\nElementSpacing = 0.5 0.5 0.5\n"
                          "ElementType = MET_UCHAR\nElementDataFile = LOCAL\n")
                with open(os.path.join(source, name), "wb") as f:
                    f.write(header.encode() + labels.tobytes())
            rows = batch("volumes", source, out, "--workers", "2")
            self.assertEqual([(r["volume"], r["label"]) for r in rows],
                             [("ball.mha", "1"), ("two.mha", "1"), ("two.mha", "2")])
            for r in rows:
                _, report = amesh.mesh_volume(os.path.join(source, r["volume"]))
                mine = [l for l in report["labels"] if str(l["label"]) == r["label"]][0]
                self.assertAlmostEqual(float(r["dice"]), round(mine["dice"], 6), places=6)
                self.assertTrue(os.path.exists(os.path.join(out, r["volume"].split(".")[0] + ".vtu")))


if __name__ == "__main__":
    unittest.main()
