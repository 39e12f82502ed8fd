"""The Python module amesh (issue 14.4), run by ctest with Debian's Python.

PYTHONPATH holds the build tree's python/ folder; AMESH names the CLI, whose answers the module
must agree with; AMESH_SHARED_DATA the shared images (the tests that need them skip without).
"""
import json
import os
import subprocess
import tempfile
import threading
import unittest

import numpy as np

import amesh

AMESH = os.environ["AMESH"]
SHARED = os.environ.get("AMESH_SHARED_DATA", "")


def cli(*args):
    done = subprocess.run([AMESH, *args, "--quiet"], capture_output=True, text=True)
    if done.returncode != 0:
        raise AssertionError(f"amesh {' '.join(args)}: {done.stderr}")
    return done.stdout


def plain(value):
    """A report as JSON would hold it: numpy arrays as lists, non-finite numbers as None."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return plain(value.tolist())
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def without_times(report):
    """The report without its wall-clock figures (they differ between two runs)."""
    if isinstance(report, dict):
        return {k: without_times(v) for k, v in report.items() if k not in ("seconds", "decode_seconds")}
    if isinstance(report, list):
        return [without_times(v) for v in report]
    return report


def square_mesh():
    """Two triangles of the unit square, regions 1 and 2."""
    points = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    cells = np.array([[0, 1, 2], [0, 2, 3]])
    return amesh.Mesh(points, cells, regions=[1, 2], cell_data={"weight": [0.5, 2.0]})


class Files(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.box = os.path.join(self.dir.name, "box.vtu")
        cli("generate", "box", "-o", self.box, "--n", "3")

    def tearDown(self):
        self.dir.cleanup()

    def test_views_share_the_mesh_arrays_and_are_read_only(self):
        m = amesh.read(self.box)
        self.assertEqual(m.points.shape, (64, 3))
        self.assertEqual(m.cells.shape, (162, 4))
        self.assertEqual(m.cells.dtype, np.int32)
        # The same memory every time (a view, not a copy), and it keeps the mesh alive.
        self.assertTrue(np.shares_memory(m.points, m.points))
        points = m.points
        del m
        self.assertEqual(points.shape, (64, 3))
        self.assertFalse(points.flags.writeable)
        with self.assertRaises(ValueError):
            points[0, 0] = 5

    def test_every_format_round_trips(self):
        m = amesh.read(self.box)
        for f in amesh.formats():
            with self.subTest(format=f["name"]):
                if f["name"] in ("off", "obj", "stl", "stl-ascii", "ply", "ply-ascii", "poly"):
                    continue  # surfaces only
                path = os.path.join(self.dir.name, "out" + f["extension"])
                amesh.write(m, path, f["name"])
                self.assertEqual(amesh.detect_format(path), f["name"])
                back = amesh.read(path)
                np.testing.assert_array_equal(back.points, m.points)
                np.testing.assert_array_equal(back.cells, m.cells)
                np.testing.assert_array_equal(back.regions, m.regions)

    def test_a_malformed_file_names_file_and_line(self):
        path = os.path.join(self.dir.name, "bad.msh")
        with open(path, "w") as f:
            f.write("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 nan 0\n$EndNodes\n")
        with self.assertRaises(amesh.ParseError) as caught:
            amesh.read(path)
        self.assertIn(path, str(caught.exception))
        self.assertIn(path + ":6:", str(caught.exception))
        self.assertIsInstance(caught.exception, ValueError)
        with self.assertRaises(amesh.FileError):
            amesh.read(os.path.join(self.dir.name, "missing.vtu"))
        with self.assertRaises(OSError):
            amesh.write(amesh.read(self.box), os.path.join(self.dir.name, "no", "such", "dir", "x.vtu"))

    def test_a_failed_write_keeps_the_old_file(self):
        path = os.path.join(self.dir.name, "keep.off")
        with open(path, "w") as f:
            f.write("old")
        with self.assertRaises(ValueError):  # a tetrahedral mesh cannot be an .off surface
            amesh.write(amesh.read(self.box), path)
        with open(path) as f:
            self.assertEqual(f.read(), "old")


class Construction(unittest.TestCase):
    def test_arrays_in(self):
        m = square_mesh()
        self.assertEqual((m.dimension, m.cell_dimension, m.cell_kind), (2, 2, "triangle"))
        np.testing.assert_array_equal(m.regions, [1, 2])
        np.testing.assert_array_equal(m.cell_data["weight"], [0.5, 2.0])
        self.assertAlmostEqual(amesh.total_measure(m), 1.0)

    def test_bad_arrays_are_refused_with_the_reason(self):
        points = np.zeros((3, 2))
        with self.assertRaisesRegex(amesh.InvalidMeshError, "vertex"):
            amesh.Mesh(points, [[0, 1, 7]])
        with self.assertRaisesRegex(ValueError, "2 or 3 columns"):
            amesh.Mesh(np.zeros((3, 4)), [[0, 1, 2]])
        with self.assertRaisesRegex(ValueError, "regions: 1 values for 2 cells"):
            amesh.Mesh(np.zeros((4, 2)), [[0, 1, 2], [0, 2, 3]], regions=[1])
        with self.assertRaisesRegex(ValueError, "integers"):  # float ids are refused, not truncated
            amesh.Mesh(np.zeros((3, 2)), np.array([[0, 1, 2.5]]))
        with self.assertRaisesRegex(ValueError, "out of range"):  # int64 ids are not wrapped
            amesh.Mesh(np.zeros((3, 2)), np.array([[0, 1, 2**32 + 2]], dtype=np.int64))
        with self.assertRaisesRegex(ValueError, "non-finite"):
            amesh.Mesh(np.array([[0, 0], [1, 0], [np.inf, 1]]), [[0, 1, 2]])


class Evaluation(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.path = os.path.join(cls.dir.name, "box.vtu")
        cli("generate", "box", "-o", cls.path, "--n", "5", "--bad-fraction", "0.2")
        cls.mesh = amesh.read(cls.path)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_agrees_with_the_cli(self):
        report = json.loads(cli("quality", self.path, "--json"))
        e = amesh.evaluate(self.mesh)
        self.assertEqual(len(e["shape"]), self.mesh.cell_count)
        self.assertAlmostEqual(float(np.min(e["shape"])), report["min"], places=12)
        names = amesh.class_names()
        counts = {names[c]: int(n) for c, n in zip(*np.unique(e["classes"], return_counts=True))}
        self.assertEqual({k: v for k, v in e["counts"].items() if v}, counts)
        self.assertEqual(sum(e["counts"].values()), self.mesh.cell_count)
        classified = json.loads(cli("classify", self.path, "--json"))
        self.assertEqual({c["class"]: c["count"] for c in classified["classes"] if c["count"]}, counts)

    def test_measures_and_angles(self):
        for name in amesh.measures():
            q = amesh.quality(self.mesh, name)
            self.assertEqual(q.shape, (self.mesh.cell_count,))
            s = amesh.quality_summary(self.mesh, name)
            self.assertAlmostEqual(s["min"], float(np.min(q)))
        e = amesh.evaluate(self.mesh)
        worst = int(np.argmin(e["min_angle"]))
        angles = amesh.cell_angles(self.mesh, worst)
        self.assertEqual(len(angles), 6)  # dihedral angles of a tetrahedron
        self.assertAlmostEqual(min(angles), e["min_angle"][worst], places=9)
        h = amesh.angle_histogram(self.mesh, 10)
        self.assertEqual(int(np.sum(h["counts"])), 6 * self.mesh.cell_count)
        with self.assertRaisesRegex(ValueError, "unknown"):
            amesh.quality(self.mesh, "beauty")

    def test_the_gil_is_released(self):
        # Two threads evaluating at once give the same answers as one.
        results = [None, None]

        def work(k):
            results[k] = amesh.evaluate(self.mesh)["shape"]

        threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        np.testing.assert_array_equal(results[0], results[1])

    def test_hull(self):
        h = amesh.hull(self.mesh)
        report = amesh.hull_report(self.mesh, h)
        self.assertTrue(report["closed"])
        self.assertEqual(report["genus"], 0)
        self.assertAlmostEqual(report["area"], 6.0, places=9)
        self.assertAlmostEqual(report["enclosed_measure"], report["mesh_measure"], places=9)
        self.assertIn("source_cell", h.cell_data)
        # One schema: the CLI's hull --json holds the same report.
        printed = json.loads(cli("hull", self.path, "-o", os.path.join(self.dir.name, "hull.vtu"), "--json"))
        for key in ("input", "output"):
            printed.pop(key)
        self.assertEqual(plain(report), printed)
        hi = amesh.hull(self.mesh, boundary=False, interfaces=True)
        self.assertGreater(hi.cell_count, 0)
        self.assertTrue(np.all(hi.cell_data["neighbour_region"] >= 0))


class Engines(unittest.TestCase):
    def test_mesh_a_pslg(self):
        square = amesh.Plc([[0, 0], [2, 0], [2, 1], [0, 1]], segments=[[0, 1], [1, 2], [2, 3], [3, 0]],
                           regions=[(0.5, 0.5, 7)])
        m, report = amesh.mesh(square, min_angle=28, max_size=0.01)
        self.assertEqual(report["engine"], "cgal2d")
        self.assertEqual(m.dimension, 2)
        self.assertAlmostEqual(amesh.total_measure(m), 2.0, places=12)
        self.assertGreaterEqual(float(np.min(amesh.quality(m, "min-angle"))), 28 - 1e-9)
        self.assertLessEqual(float(np.max(amesh.quality(m, "shape"))), 1.0 + 1e-12)
        np.testing.assert_array_equal(np.unique(m.regions), [7])

    def test_engine_errors_keep_their_kind(self):
        square = amesh.Plc([[0, 0], [1, 0], [1, 1]], segments=[[0, 1], [1, 2], [2, 0]])
        with self.assertRaisesRegex(ValueError, "engine"):
            amesh.mesh(square, engine="nonesuch")
        with self.assertRaisesRegex(ValueError, "segments: point id 9"):
            amesh.Plc([[0, 0], [1, 0]], segments=[[0, 9]])
        with self.assertRaises(ValueError):  # beyond the cell budget
            amesh.mesh(square, max_size=1e-12)
        with self.assertRaisesRegex(ValueError, "radius-edge ratio 1e\\+17 is out of range"):
            amesh.mesh(square, engine="cgal2d", radius_edge=1e17)
        with self.assertRaisesRegex(ValueError, "time limits must be finite"):
            amesh.mesh(square, time_limit=float("nan"))
        m, _ = amesh.mesh(square, time_limit=30)
        self.assertGreater(m.cell_count, 0)

    def test_remesh_keeps_the_volume_and_regions(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "box.vtu")
            cli("generate", "box", "-o", path, "--n", "3")
            box = amesh.read(path)
        m, report = amesh.remesh(box, radius_edge=1.5)
        self.assertEqual(report["engine"], "tetgen")
        self.assertAlmostEqual(amesh.total_measure(m), 1.0, places=9)
        self.assertEqual(sorted(set(m.regions.tolist())), sorted(set(box.regions.tolist())))


    def test_netgen_gmsh_and_the_engine_comparison(self):
        """Issue 31: the new engines through remesh, their settings described, and compare_engines
        as amesh compare-engines prints it."""
        d = tempfile.TemporaryDirectory()
        self.addCleanup(d.cleanup)
        path = os.path.join(d.name, "box.vtu")
        cli("generate", "box", "-o", path, "--n", "3", "--one-region")
        box = amesh.read(path)
        for engine in ("netgen", "gmsh"):
            m, report = amesh.remesh(box, engine=engine)
            self.assertEqual(report["engine"], engine)
            self.assertAlmostEqual(amesh.total_measure(m), 1.0, places=9)
            self.assertGreater(report["worker_peak_bytes"], 0)
        info = amesh.engine_info("gmsh")
        self.assertIn("Keeps the surface triangles", info["guarantees"])
        self.assertEqual([o["name"] for o in info["options"]], ["algorithm", "threads", "size_max", "optimise"])
        with self.assertRaisesRegex(ValueError, "fineness must be between 0 and 1"):
            amesh.remesh(box, engine="netgen", options={"fineness": 2})
        rows = amesh.compare_engines(box, engines=["tetgen", "netgen", "gmsh"], radius_edge=2,
                                     options={"tetgen": {"refinement_passes": 2}})
        self.assertEqual([r["outcome"] for r in rows], ["meshed", "refused", "refused"])
        self.assertIn("radius-edge", rows[1]["why"])
        self.assertEqual(rows[0]["cells"], rows[0]["mesh"].cell_count)
        self.assertGreater(rows[0]["min_angle"], 0)
        csv = cli("compare-engines", path, "--engines", "tetgen,netgen,gmsh", "--radius-edge", "2",
                  "--option", "tetgen:refinement_passes=2", "--csv")
        self.assertEqual(csv.splitlines()[1].split(",")[2], str(rows[0]["cells"]))
        # The 2D engines remesh a plane mesh's domain: the same area, the regions' ids.
        img = np.zeros((30, 40, 3), np.uint8)
        img[:, 20:] = (255, 128, 0)
        plane, _ = amesh.mesh_image(img, threshold=4)
        for engine in ("netgen2d", "gmsh2d"):
            m, report = amesh.remesh(plane, engine=engine, max_size=2.0)
            self.assertEqual(report["engine"], engine)
            self.assertEqual(m.dimension, 2)
            self.assertAlmostEqual(amesh.total_measure(m), amesh.total_measure(plane), places=6)
            self.assertGreater(m.cell_count, plane.cell_count)
        self.assertEqual(amesh.engine_info("netgen2d")["dimension"], 2)
        m, report = amesh.remesh(plane, min_angle=25, max_size=2.0)  # cgal2d by default in 2D
        self.assertEqual(report["engine"], "cgal2d")
        self.assertGreaterEqual(min(amesh.quality(m, "min-angle")), 25 - 1e-9)

class Images(unittest.TestCase):
    def test_a_two_colour_split_needs_only_its_edge(self):
        img = np.zeros((30, 40, 3), np.uint8)
        img[:, 20:] = (255, 128, 0)
        m, report = amesh.mesh_image(img, threshold=4)
        self.assertEqual(m.dimension, 2)
        self.assertEqual((report["width"], report["height"]), (40, 30))
        self.assertAlmostEqual(amesh.total_measure(m), 39 * 29, places=9)  # pixel centres' rectangle
        colours = m.point_data["color"]
        self.assertEqual(colours.shape, (m.vertex_count, 4))
        self.assertGreater(report["psnr_db"], 20)

    def test_array_and_file_give_the_same_mesh(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "p.png")
            cli("generate", "picture", "-o", path, "--width", "120", "--height", "90")
            from_file, file_report = amesh.mesh_image(path, threshold=6)
            mesh_path = os.path.join(d, "p.vtu")
            cli("image", path, "-o", mesh_path, "--threshold", "6")
            from_cli = amesh.read(mesh_path)
        np.testing.assert_array_equal(from_file.cells, from_cli.cells)
        np.testing.assert_allclose(from_file.points, from_cli.points)
        self.assertEqual(file_report["vertices"], from_cli.vertex_count)

    def test_image_report_equals_the_cli_json(self):
        # One schema (core's report tree): the CLI's --json and Python's dict hold the same report.
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "p.png")
            cli("generate", "picture", "-o", path, "--width", "120", "--height", "90")
            _, report = amesh.mesh_image(path, threshold=6)
            printed = json.loads(cli("image", path, "-o", os.path.join(d, "p.vtu"), "--threshold", "6", "--json"))
        for key in ("input", "output", "mode", "threshold", "thinning", "decode_seconds"):  # the command's own fields
            printed.pop(key, None)
        self.assertIn("quality", report)
        self.assertEqual(without_times(plain(report)), without_times(printed))

    def test_grey_uint16_and_float_arrays(self):
        ramp = np.tile(np.linspace(0, 1, 50), (20, 1))
        a, ra = amesh.mesh_image(ramp.astype(np.float32), threshold=2)
        b, rb = amesh.mesh_image((ramp * 65535).astype(np.uint16), threshold=2)
        self.assertEqual(a.vertex_count, b.vertex_count)
        self.assertAlmostEqual(ra["psnr_db"], rb["psnr_db"], places=3)
        with self.assertRaisesRegex(ValueError, "channels"):
            amesh.mesh_image(np.zeros((4, 4, 5), np.uint8))

    @unittest.skipUnless(os.path.isdir(os.path.join(SHARED, "images")), "no shared images")
    def test_a_shared_image_with_its_report(self):
        m, report = amesh.mesh_image(os.path.join(SHARED, "images", "BrainT1Slice.png"), threshold=8)
        self.assertEqual(report["vertices"], m.vertex_count)
        self.assertGreater(report["psnr_db"], 25)
        self.assertEqual(set(report["seconds"]), {"classify", "importance", "thinning", "remesh", "engine", "colour_and_fidelity"})
        self.assertEqual(report["strategy"], "threshold")
        self.assertEqual(report["vertex_colours"], "sampled")

    @unittest.skipUnless(os.path.isdir(os.path.join(SHARED, "images")), "no shared images")
    def test_error_driven_strategy(self):
        path = os.path.join(SHARED, "images", "BrainT1Slice.png")
        m, report = amesh.mesh_image(path, strategy="error", vertices=11652)
        self.assertEqual(m.vertex_count, 11652)
        self.assertEqual(report["strategy"], "error")
        self.assertEqual(report["vertex_colours"], "fitted")
        self.assertGreater(report["psnr_db"], 38.12 + 1)  # the greedy anchor plus 1 dB
        d, dreport = amesh.mesh_image(path, strategy="error", vertices=11652, flips=False)
        self.assertEqual(d.vertex_count, 11652)
        self.assertLess(dreport["psnr_db"], report["psnr_db"])  # the flips help
        t, treport = amesh.mesh_image(path, strategy="error", psnr=35)
        self.assertGreaterEqual(treport["psnr_db"], 35)
        self.assertLess(t.vertex_count, 11652)
        with self.assertRaises(ValueError):
            amesh.mesh_image(path, strategy="error")
        with self.assertRaises(ValueError):
            amesh.mesh_image(path, vertices=100)


class RefineAndCollide(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        path = os.path.join(cls.dir.name, "box.vtu")
        cli("generate", "box", "-o", path, "--n", "4", "--bad-fraction", "0.3", "--seed", "3")
        cls.box = amesh.read(path)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_refine_never_makes_the_worst_cell_worse(self):
        before = float(np.min(amesh.quality(self.box)))
        m, report = amesh.refine(self.box, below=0.4, max_iterations=5)
        after = float(np.min(amesh.quality(m)))
        self.assertGreaterEqual(after, before)
        self.assertEqual(report["history"][0]["iteration"], 0)
        self.assertAlmostEqual(report["history"][0]["worst"], before, places=12)
        self.assertAlmostEqual(amesh.total_measure(m), amesh.total_measure(self.box), places=9)  # boundary kept
        self.assertTrue(report["reason"])
        # As the CLI: a negative threshold and a degree outside 0..100 are refused (they were taken).
        with self.assertRaisesRegex(ValueError, "below must not be negative"):
            amesh.refine(self.box, below=-1.0)
        with self.assertRaisesRegex(ValueError, "degree must lie in 0..100"):
            amesh.refine(self.box, below=0.4, min_degree=float("nan"))
        with self.assertRaisesRegex(ValueError, "time limit must lie in"):
            amesh.refine(self.box, below=0.4, time_limit=1e308)

    def test_refine_report_equals_the_cli_json(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "box.vtu")
            amesh.write(self.box, path)
            _, report = amesh.refine(self.box, below=0.4, max_iterations=3, strategy="improve")
            printed = json.loads(cli("refine", path, "-o", os.path.join(d, "r.vtu"), "--below", "0.4", "--max-iterations", "3",
                                     "--strategy", "improve", "--json"))
        for key in ("input", "output"):
            printed.pop(key)
        self.assertEqual(report["stop"], printed["stop"])
        self.assertEqual(without_times(plain(report)), without_times(printed))

    def test_refine_refuses_a_threshold_with_classes(self):
        with self.assertRaisesRegex(ValueError, "class target takes no threshold"):
            amesh.refine(self.box, below=0.4, classes=["sliver"])

    def test_refine_with_further_bounds(self):
        # also: every cell must meet these too; the history has the lowest relative value (1: met).
        m, report = amesh.refine(self.box, measure="min-dihedral", below=20, also={"max-dihedral": 150, "shape": 0.2},
                                 strategy="improve", max_iterations=5)
        first, best = report["history"][0], report["history"][report["best_iteration"]]
        self.assertIn("relative", first)
        self.assertGreaterEqual(best["relative"], first["relative"])
        self.assertLess(first["relative"], 1.0)
        with self.assertRaises(ValueError):
            amesh.refine(self.box, also={"blob": 1.0})

    def test_collide_along_a_path(self):
        steps = amesh.collide(self.box, self.box, mode="overlap", move=(2, 0, 0), steps=4)
        self.assertEqual(len(steps), 5)
        self.assertEqual(steps[0]["tagged_count"], self.box.cell_count)  # overlap: a copy in place
        self.assertEqual(steps[-1]["tagged_count"], 0)  # moved clear
        self.assertTrue(all(a["tagged_count"] >= b["tagged_count"] for a, b in zip(steps, steps[1:])))
        half = amesh.collide(self.box, self.box, mode="vertex", move=(0.5, 0, 0), steps=1)[-1]
        self.assertEqual(int(np.sum(half["tagged"])), half["tagged_count"])
        free = amesh.collision_free(self.box, half["tagged"])
        self.assertEqual(free.cell_count, self.box.cell_count - half["tagged_count"])


    def test_the_cli_checks_apply_to_python_too(self):
        # Issue 28.7 and 28.15: one validation for both front ends.
        for bad in ([float("nan"), 0.2, 0.1], [float("inf"), 0, 0]):
            with self.assertRaisesRegex(ValueError, "finite"):
                amesh.collide(self.box, self.box, move=bad, steps=2)
        with self.assertRaisesRegex(ValueError, "finite"):
            amesh.collide(self.box, self.box, degrees=float("nan"), steps=2)
        with self.assertRaisesRegex(ValueError, "finite"):
            amesh.collide(self.box, self.box, move=(1, 0, 0), pivot=[float("nan"), 0, 0], steps=2)
        with self.assertRaisesRegex(ValueError, "steps"):
            amesh.collide(self.box, self.box, move=(1, 0, 0), steps=2**31 - 1)
        with self.assertRaisesRegex(ValueError, "at most 1"):
            amesh.refine(self.box, below=3.5)
        with self.assertRaisesRegex(ValueError, "out of range"):
            amesh.cell_angles(self.box, -1)


class Volumes(unittest.TestCase):
    """3D images: volume_info and mesh_volume from arrays and files, against the CLI."""

    def ball(self):
        z, y, x = np.mgrid[0:30, 0:30, 0:30]
        labels = np.zeros((30, 30, 30), np.uint8)
        labels[((x - 15) ** 2 + (y - 15) ** 2 + (z - 15) ** 2) < 100] = 3
        labels[20:26, 4:26, 4:26] = 5  # a block above the ball (z 20..25)
        return labels

    def test_array_in_mesh_and_report_out(self):
        labels = self.ball()
        info = amesh.volume_info(labels, spacing=(0.5, 0.5, 2.0))
        self.assertEqual(info["dims"], [30, 30, 30])
        self.assertEqual([l["label"] for l in info["labels"]], [0, 3, 5])
        self.assertEqual(info["labels"][2]["voxels"], int((labels == 5).sum()))
        mesh, report = amesh.mesh_volume(labels, spacing=(0.5, 0.5, 0.5), facet_distance=0.1, perturb=False)
        self.assertEqual(set(np.unique(mesh.regions)), {3, 5})
        for entry in report["labels"]:
            self.assertLess(abs(entry["relative_error"]), 0.05)
            self.assertGreater(entry["dice"], 0.9)
        # z is the array's first axis: the block lies at z >= 20 voxels = 10 units.
        block = mesh.points[np.unique(mesh.cells[np.asarray(mesh.regions) == 5])]
        self.assertGreater(block[:, 2].min(), 9.0)
        only, _ = amesh.mesh_volume(labels, spacing=(0.5, 0.5, 0.5), ignore=[5], perturb=False)
        self.assertEqual(set(np.unique(only.regions)), {3})

    def test_turned_file_places_the_mesh(self):
        """A NRRD whose axes are turned (x -> world y, y -> world -x): read_volume reports the
        direction, mesh_volume places the mesh there, volume_fidelity measures it back."""
        labels = self.ball()
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "turned.nrrd")
            with open(path, "wb") as f:
                f.write(b"NRRD0004\ntype: uchar\ndimension: 3\nsizes: 30 30 30\n"
                        b"space directions: (0,1,0) (-1,0,0) (0,0,1)\nspace origin: (0,0,0)\n"
                        b"encoding: raw\n\n" + labels.tobytes())
            _, meta = amesh.read_volume(path)
            self.assertEqual(list(meta["direction"]), [0, -1, 0, 1, 0, 0, 0, 0, 1])
            mesh, report = amesh.mesh_volume(path, method="conforming")
            # The block (z >= 20) spans x voxels 4..25 -> world y 3.5..25.5, y voxels -> world -x.
            block = np.asarray(mesh.points)[np.unique(np.asarray(mesh.cells)[np.asarray(mesh.regions) == 5])]
            self.assertAlmostEqual(block[:, 1].min(), 3.5)
            self.assertAlmostEqual(block[:, 0].max(), -3.5)
            back = amesh.volume_fidelity(path, mesh)
            for entry in back["labels"]:
                self.assertAlmostEqual(entry["dice"], 1.0)
                self.assertLess(abs(entry["relative_error"]), 1e-9)

    def test_errors(self):
        labels = self.ball()
        with self.assertRaises(ValueError):
            amesh.mesh_volume(labels, labels=[9])
        with self.assertRaises(ValueError):
            amesh.mesh_volume(labels.astype(np.float32))  # no isovalue: no labels
        with self.assertRaises(ValueError):
            amesh.mesh_volume(labels[0])
        with self.assertRaises(ValueError):
            amesh.mesh_volume(labels, method="voxels")
        with self.assertRaises(ValueError):
            amesh.mesh_volume(labels, method="thesis", threshold=101)
        with self.assertRaises(OSError):
            amesh.mesh_volume("/nonexistent/volume.nii")

    def test_thesis_method_labels_and_grey(self):
        labels = self.ball()
        mesh, report = amesh.mesh_volume(labels, spacing=(0.5, 0.5, 0.5), method="thesis")
        self.assertEqual(report["method"], "thesis")
        self.assertEqual(set(np.unique(mesh.regions)), {3, 5})
        self.assertEqual(report["refinement"], "")  # no refinement after thesis unless asked
        self.assertNotIn("psnr", report["thesis"])
        for entry in report["labels"]:
            self.assertGreater(entry["dice"], 0.9)
        # Grey values: a smooth ball; thinning keeps fewer points, the PSNR is reported.
        z, y, x = np.mgrid[0:24, 0:24, 0:24]
        r = np.sqrt((x - 11.5) ** 2 + (y - 11.5) ** 2 + (z - 11.5) ** 2)
        grey = (200 / (1 + np.exp((r - 7) * 1.5))).astype(np.uint8)
        plain, a = amesh.mesh_volume(grey, method="thesis", grey=True, threshold=2)
        thin, b = amesh.mesh_volume(grey, method="thesis", grey=True, threshold=2, thinning=2)
        self.assertGreater(a["thesis"]["psnr"], 30)
        self.assertLess(b["thesis"]["kept_voxels"], a["thesis"]["kept_voxels"])
        self.assertEqual(len(plain.point_data["value"]), len(plain.points))
        self.assertLess(len(thin.points), len(plain.points))

    def test_conforming_method_is_exact(self):
        labels = self.ball()
        mesh, report = amesh.mesh_volume(labels, spacing=(0.5, 0.5, 0.5), method="conforming")
        self.assertEqual(report["method"], "conforming")
        self.assertEqual(set(np.unique(mesh.regions)), {3, 5})
        for entry in report["labels"]:
            self.assertAlmostEqual(entry["relative_error"], 0.0, places=9)
            self.assertEqual(entry["dice"], 1.0)
        self.assertLess(report["interface_distance"]["max_voxels"], 1e-9)

    @unittest.skipUnless(os.path.isdir(os.path.join(SHARED, "volumes")), "no shared volumes")
    def test_liver_as_the_cli(self):
        path = os.path.join(SHARED, "volumes", "liver.inr.gz")
        mesh, report = amesh.mesh_volume(path, facet_size=6, facet_distance=4, cell_size=8)
        with tempfile.TemporaryDirectory() as tmp:
            out = subprocess.run([AMESH, "volume", path, "-o", os.path.join(tmp, "l.vtu"), "--facet-size", "6",
                                  "--facet-distance", "4", "--cell-size", "8", "--json"],
                                 check=True, capture_output=True, text=True)
        cli = json.loads(out.stdout)
        self.assertEqual(cli["cells"], len(mesh.cells))
        self.assertEqual([l["dice"] for l in cli["labels"]], [l["dice"] for l in report["labels"]])


class Meshio(unittest.TestCase):
    def test_round_trip(self):
        import meshio

        m = square_mesh()
        mm = amesh.to_meshio(m)
        self.assertIsInstance(mm, meshio.Mesh)
        back = amesh.from_meshio(mm)
        np.testing.assert_array_equal(back.points, m.points)
        np.testing.assert_array_equal(back.cells, m.cells)
        np.testing.assert_array_equal(back.regions, m.regions)
        np.testing.assert_array_equal(back.cell_data["weight"], m.cell_data["weight"])

    def test_meshio_files_through_meshio(self):
        import meshio

        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "box.vtu")
            cli("generate", "box", "-o", path, "--n", "3")
            box = amesh.read(path)
            # meshio's Gmsh 4.1 writer drops physical tags (see tests/interop): Gmsh 2.2 here.
            for name, fmt in [("a.msh", "gmsh22"), ("b.mesh", "medit"), ("c.vtk", "vtk"), ("d.vtu", "vtu")]:
                with self.subTest(file=name):
                    out = os.path.join(d, name)
                    meshio.write(out, amesh.to_meshio(box), file_format=fmt)
                    back = amesh.from_meshio(meshio.read(out))
                    np.testing.assert_array_equal(back.cells, box.cells)
                    np.testing.assert_array_equal(back.regions, box.regions)
                    direct = amesh.read(out)  # and our own reader agrees
                    np.testing.assert_array_equal(direct.cells, box.cells)

    def test_mixed_cells_keep_the_highest_dimension(self):
        import meshio

        points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
        mm = meshio.Mesh(points, [("triangle", [[0, 1, 2]]), ("tetra", [[0, 1, 2, 3]]), ("quad", [[0, 1, 2, 3]])],
                         cell_data={"medit:ref": [[5], [9], [1]]})
        m = amesh.from_meshio(mm)
        self.assertEqual(m.cell_kind, "tetrahedron")
        np.testing.assert_array_equal(m.regions, [9])
        with self.assertRaisesRegex(amesh.InvalidMeshError, "quad"):
            amesh.from_meshio(meshio.Mesh(points, [("quad", [[0, 1, 2, 3]])]))


if __name__ == "__main__":
    unittest.main()
