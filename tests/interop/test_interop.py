"""Interoperability with real third-party readers and writers (issue 14.3).

meshio (python3-meshio) and Gmsh (python3-gmsh) read every file `amesh` writes in their formats
with the same points, cells and regions, and `amesh` reads what they write, ASCII and binary.
Run by ctest with Debian's Python; AMESH names the CLI under test.
"""
import json
import os
import subprocess
import tempfile
import unittest

import gmsh
import meshio
import numpy as np

AMESH = os.environ["AMESH"]


def amesh(*args):
    done = subprocess.run([AMESH, *args, "--quiet"], capture_output=True, text=True)
    if done.returncode != 0:
        raise AssertionError(f"amesh {' '.join(args)} failed ({done.returncode}): {done.stderr}")
    return done.stdout


def info(path):
    return json.loads(amesh("info", path, "--json"))


def cells_of(mesh, kind):
    """All cells of one type (meshio splits them into blocks), in file order."""
    blocks = [c.data for c in mesh.cells if c.type == kind]
    return np.concatenate(blocks) if blocks else np.zeros((0, 0), dtype=int)


def cell_data_of(mesh, key, kind):
    # meshio gives legacy VTK's arrays a component axis: one value per cell either way.
    return np.concatenate([d.reshape(len(d)) for d, c in zip(mesh.cell_data[key], mesh.cells) if c.type == kind])


class Gmsh:
    """The Gmsh API in a context: initialise, silence, finalise."""

    def __enter__(self):
        gmsh.initialize()
        gmsh.option.setNumber("General.Terminal", 0)
        return gmsh

    def __exit__(self, *exc):
        gmsh.finalize()


def gmsh_contents(path, dim):
    """Nodes (tag -> xyz), elements of `dim` as node-tag rows, and physical tag per element."""
    with Gmsh() as g:
        g.open(path)
        tags, coords, _ = g.model.mesh.getNodes()
        xyz = dict(zip(tags.tolist(), coords.reshape(-1, 3).tolist()))
        rows, physical = [], []
        for d, entity in g.model.getEntities(dim):
            groups = g.model.getPhysicalGroupsForEntity(d, entity)
            types, _, nodes = g.model.mesh.getElements(d, entity)
            for t, n in zip(types, nodes):
                k = g.model.mesh.getElementProperties(t)[3]
                block = n.reshape(-1, k)
                rows.extend(block.tolist())
                physical.extend([groups[0] if len(groups) else 0] * len(block))
        return xyz, rows, physical


class WeWriteTheyRead(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.box = os.path.join(cls.dir.name, "box.vtu")
        amesh("generate", "box", "-o", cls.box, "--n", "4")
        cls.hull = os.path.join(cls.dir.name, "hull.vtu")
        amesh("hull", cls.box, "-o", cls.hull)
        # The same surface without cell attributes: meshio 5.0's binary PLY reader reads face
        # properties beside the vertex list column by column, not record by record as PLY
        # stores them (VTK's reader reads our file), so binary PLY is checked without them.
        cls.plain_hull = os.path.join(cls.dir.name, "hull.off")
        amesh("convert", cls.hull, cls.plain_hull)
        # The reference: our own .vtu as meshio reads it (VTK's XML writer made it).
        cls.ref = meshio.read(cls.box)
        cls.ref_tets = cells_of(cls.ref, "tetra")
        cls.ref_regions = cell_data_of(cls.ref, "region", "tetra")

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def test_reference_is_the_box(self):
        self.assertEqual(self.ref.points.shape, (125, 3))
        self.assertEqual(len(self.ref_tets), 384)
        self.assertEqual(sorted(set(self.ref_regions.tolist())), [1, 2])

    def test_meshio_reads_our_volume_formats(self):
        region_keys = {".msh": "gmsh:physical", ".vtk": "region", ".mesh": "medit:ref", ".ele": "tetgen:ref"}
        for fmt, name in [("msh4", "a.msh"), ("msh2", "b.msh"), ("msh4-binary", "c.msh"), ("msh2-binary", "d.msh"),
                          ("vtk", "e.vtk"), ("mesh", "f.mesh"), ("node", "g.ele")]:
            with self.subTest(format=fmt):
                out = self.path(name)
                amesh("convert", self.box, out, "--to", fmt)
                m = meshio.read(out if not out.endswith(".ele") else out[:-4] + ".node")
                np.testing.assert_array_equal(m.points, self.ref.points)
                np.testing.assert_array_equal(cells_of(m, "tetra"), self.ref_tets)
                key = region_keys[os.path.splitext(name)[1]]
                np.testing.assert_array_equal(cell_data_of(m, key, "tetra"), self.ref_regions)

    def test_meshio_reads_our_surface_formats(self):
        ref = meshio.read(self.hull)
        ref_tris = cells_of(ref, "triangle")
        self.assertEqual(len(ref_tris), 192)
        for fmt, name in [("off", "s.off"), ("obj", "s.obj"), ("ply", "s.ply"), ("ply-ascii", "t.ply"),
                          ("stl", "s.stl"), ("stl-ascii", "t.stl"), ("msh4-binary", "s.msh")]:
            with self.subTest(format=fmt):
                out = self.path(name)
                amesh("convert", self.plain_hull if fmt == "ply" else self.hull, out, "--to", fmt)
                m = meshio.read(out)
                tris = cells_of(m, "triangle")
                self.assertEqual(len(tris), len(ref_tris))
                # STL stores corner coordinates (meshio merges them again): compare triangles by
                # their corners; the others keep the vertex numbering.
                a = np.sort(ref.points[ref_tris].reshape(len(ref_tris), -1), axis=0)
                b = np.sort(m.points[tris].reshape(len(tris), -1), axis=0)
                tolerance = 1e-6 if fmt == "stl" else 0  # binary STL is single precision
                np.testing.assert_allclose(b, a, rtol=0, atol=tolerance)
                if fmt == "ply-ascii":  # regions and cell attributes as face properties
                    np.testing.assert_array_equal(m.cell_data["region"][0], cell_data_of(ref, "region", "triangle"))
                    np.testing.assert_array_equal(m.cell_data["source_cell"][0], cell_data_of(ref, "source_cell", "triangle"))

    def test_gmsh_reads_our_msh_files(self):
        for fmt in ["msh4", "msh2", "msh4-binary", "msh2-binary"]:
            with self.subTest(format=fmt):
                out = self.path(f"gmsh-{fmt}.msh")
                amesh("convert", self.box, out, "--to", fmt)
                xyz, rows, physical = gmsh_contents(out, 3)
                self.assertEqual(len(xyz), 125)
                points = np.array([xyz[t] for t in sorted(xyz)])
                np.testing.assert_array_equal(points, self.ref.points)
                # Gmsh groups elements by entity; compare as a multiset of (nodes, region).
                theirs = sorted((tuple(int(v) - 1 for v in r), int(p)) for r, p in zip(rows, physical))
                ours = sorted((tuple(int(v) for v in r), int(p)) for r, p in zip(self.ref_tets, self.ref_regions))
                self.assertEqual(theirs, ours)


class TheyWriteWeRead(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        box = os.path.join(cls.dir.name, "box.vtu")
        amesh("generate", "box", "-o", box, "--n", "3")
        cls.ref = meshio.read(box)
        cls.ref_info = info(box)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def assert_same_mesh(self, path, expected_format, regions_kept=True):
        got = info(path)
        for key in ["vertices", "cells", "cell_kind"]:
            self.assertEqual(got[key], self.ref_info[key], f"{path}: {key}")
        self.assertEqual(got["regions"], self.ref_info["regions"] if regions_kept else {})
        np.testing.assert_allclose(got["bounds"], self.ref_info["bounds"], rtol=0, atol=1e-10)
        self.assertAlmostEqual(got["total_measure"], self.ref_info["total_measure"], places=9)
        if expected_format:
            self.assertEqual(got["format"], expected_format)
        # Connectivity too: back through our ASCII writer, compared cell by cell.
        back = self.path("back.msh")
        amesh("convert", path, back, "--to", "msh2")
        m = meshio.read(back)
        # meshio's ASCII .vtu keeps 12 digits; every other file the exact doubles.
        np.testing.assert_allclose(m.points, self.ref.points, rtol=0, atol=1e-11 if path.endswith("g.vtu") else 0)
        np.testing.assert_array_equal(cells_of(m, "tetra"), cells_of(self.ref, "tetra"))

    def test_meshio_written_files(self):
        regions = cell_data_of(self.ref, "region", "tetra").astype(np.int32)
        tets = cells_of(self.ref, "tetra")
        gmsh_tags = {"gmsh:physical": [regions], "gmsh:geometrical": [regions]}
        # meshio 5.0 writes Gmsh 4.1 without $Entities, all elements in one block of entity 1:
        # the physical tags are not in the file (Gmsh itself reads no physical groups from it).
        cases = [
            ("a.msh", "gmsh22", False, "msh2", gmsh_tags, True),
            ("b.msh", "gmsh22", True, "msh2-binary", gmsh_tags, True),
            ("c.msh", "gmsh", False, "msh4", gmsh_tags, False),
            ("d.msh", "gmsh", True, "msh4-binary", gmsh_tags, False),
            ("e.vtk", "vtk", False, "vtk", {"region": [regions]}, True),
            ("f.vtk", "vtk", True, "vtk", {"region": [regions]}, True),
            ("g.vtu", "vtu", False, "vtu", {"region": [regions]}, True),
            ("h.vtu", "vtu", True, "vtu", {"region": [regions]}, True),
            ("i.mesh", "medit", None, "mesh", {"medit:ref": [regions]}, True),
        ]
        for name, fmt, binary, ours, data, regions_kept in cases:
            with self.subTest(file=name, binary=binary):
                out = self.path(name)
                mesh = meshio.Mesh(self.ref.points, [("tetra", tets)], cell_data=data)
                kwargs = {} if binary is None else {"binary": binary}
                meshio.write(out, mesh, file_format=fmt, **kwargs)
                self.assert_same_mesh(out, ours, regions_kept)

    def test_gmsh_written_files(self):
        # Gmsh meshes two boxes (physical volumes 5 and 6) and saves them in each variant.
        variants = [("msh2", 2.2, 0), ("msh2-binary", 2.2, 1), ("msh4", 4.1, 0), ("msh4-binary", 4.1, 1)]
        with Gmsh() as g:
            g.model.add("two boxes")
            a = g.model.occ.addBox(0, 0, 0, 1, 1, 1)
            b = g.model.occ.addBox(1, 0, 0, 1, 1, 1)
            g.model.occ.fragment([(3, a)], [(3, b)])
            g.model.occ.synchronize()
            volumes = [t for _, t in g.model.getEntities(3)]
            for tag, volume in zip([5, 6], volumes):
                g.model.addPhysicalGroup(3, [volume], tag)
            g.option.setNumber("Mesh.MeshSizeMax", 0.3)
            g.model.mesh.generate(3)
            _, counts, _ = g.model.mesh.getElements(3)
            expected_cells = sum(len(c) for c in counts)
            expected_per_region = {}
            for tag, volume in zip([5, 6], volumes):
                _, t, _ = g.model.mesh.getElements(3, volume)
                expected_per_region[str(tag)] = sum(len(x) for x in t)
            node_tags, _, _ = g.model.mesh.getNodes()
            paths = []
            for ours, version, binary in variants:
                g.option.setNumber("Mesh.MshFileVersion", version)
                g.option.setNumber("Mesh.Binary", binary)
                path = self.path(f"gmsh-{ours}.msh")
                g.write(path)
                paths.append((ours, path))
        for ours, path in paths:
            with self.subTest(variant=ours):
                got = info(path)
                self.assertEqual(got["format"], ours)
                self.assertEqual(got["cell_kind"], "tetrahedron")
                self.assertEqual(got["cells"], expected_cells)
                self.assertEqual(got["regions"], expected_per_region)
                self.assertAlmostEqual(got["total_measure"], 2.0, places=9)
                self.assertEqual(got["inverted_cells"], 0)
                # Gmsh's file keeps every node, also those of the surfaces only; ours the same count.
                self.assertEqual(got["vertices"], len(node_tags))


if __name__ == "__main__":
    unittest.main()
