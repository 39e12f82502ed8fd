"""Adaptive Mesh Studio's core in Python.

Meshes are numpy arrays (points (n, d) float64, cells (m, p + 1) int32, optional regions (m,)),
read-only views of the mesh's own arrays. The functions:

  read, write, formats, detect_format      mesh files (the CLI's formats)
  quality, quality_summary, evaluate,      per-cell quality, angles, classes and degrees
  classify, cell_angles, angle_histogram
  hull, hull_report                        boundary faces and region interfaces
  read_plc, Plc, mesh, remesh, engines     the mesher engines (cgal2d, cgal3d, tetgen)
  mesh_image                               image meshing with its report (PSNR, stage times)
  read_volume, volume_info, mesh_volume,   3D images (CT, MRI, segmentations) to tetrahedra, per-label
  volume_fidelity                          fidelity (volume and Dice) of any mesh against labels
  refine                                   quality refinement with its iteration history
  collide, collision_free                  collision of two meshes along a path
  from_meshio, to_meshio                   meshio.Mesh in and out

Errors: ParseError, InvalidMeshError and InvalidArgumentError are ValueErrors, FileError is an
OSError, EngineError and Cancelled are amesh.Error (a RuntimeError); the message names the file,
the line and the problem.
"""
from ._amesh import *  # noqa: F401,F403
from ._amesh import Mesh, __version__  # noqa: F401

import numpy as _np

# meshio's cell types for our cell dimensions, and back.
_MESHIO_TYPES = {0: "vertex", 1: "line", 2: "triangle", 3: "tetra"}
_DIMENSION_OF = {v: k for k, v in _MESHIO_TYPES.items()}
# Cell data that other programs use for region (material) ids, in order of preference.
_REGION_KEYS = ("region", "gmsh:physical", "medit:ref", "tetgen:ref", "CellEntityIds", "cell_tags")


def to_meshio(mesh):
    """The mesh as a meshio.Mesh: one cell block, regions as cell data "region" (and
    "gmsh:physical"/"gmsh:geometrical", so that meshio's Gmsh writers keep them), the point and
    cell data under their names."""
    import meshio

    cell_data = {name: [_np.asarray(values)] for name, values in mesh.cell_data.items()}
    if mesh.regions is not None:
        regions = _np.asarray(mesh.regions)
        cell_data["region"] = [regions]
        cell_data["gmsh:physical"] = [regions]
        cell_data["gmsh:geometrical"] = [regions]
    return meshio.Mesh(
        _np.array(mesh.points),
        [(_MESHIO_TYPES[mesh.cell_dimension], _np.array(mesh.cells))],
        point_data={name: _np.array(values) for name, values in mesh.point_data.items()},
        cell_data=cell_data,
    )


def from_meshio(m, dimension=None):
    """A Mesh from a meshio.Mesh: the cells of the highest simplex dimension present (tetra,
    triangle, line, vertex; higher-order cells keep their corners), their regions from the first
    of "region", "gmsh:physical", "medit:ref", "tetgen:ref", "CellEntityIds", "cell_tags", the
    other numeric cell and point data as attributes. The points become 2D when they have two
    columns, or when `dimension` is 2, or when nothing is 3D (every z is 0 and no tetrahedra)."""
    corners = {"tetra10": "tetra", "triangle6": "triangle", "line3": "line"}
    blocks = [(corners.get(b.type, b.type), i, b.data) for i, b in enumerate(m.cells)]
    blocks = [(t, i, d) for t, i, d in blocks if t in _DIMENSION_OF]
    if not blocks:
        kinds = ", ".join(sorted({b.type for b in m.cells})) or "none"
        raise InvalidMeshError(f"the meshio mesh has no simplex cells (it has: {kinds}); amesh takes vertex, line, triangle and tetra cells")
    p = max(_DIMENSION_OF[t] for t, _, _ in blocks)
    chosen = [(i, d[:, : p + 1]) for t, i, d in blocks if _DIMENSION_OF[t] == p]
    cells = _np.concatenate([d for _, d in chosen]).astype(_np.int32)

    def gathered(key):
        """The cell data of the chosen blocks, one row per cell (None unless numeric)."""
        values = [_np.asarray(m.cell_data[key][i]) for i, _ in chosen]
        if not all(_np.issubdtype(v.dtype, _np.number) for v in values):
            return None
        values = _np.concatenate([v.reshape(len(v), -1) for v in values])
        return values[:, 0] if values.shape[1] == 1 else values

    regions = None
    for key in _REGION_KEYS:
        if key in m.cell_data:
            values = gathered(key)
            if values is not None and values.ndim == 1:
                regions = values.astype(_np.int32)
                break
    cell_data = {}
    for key in m.cell_data:
        if key in _REGION_KEYS or key == "gmsh:geometrical":
            continue
        values = gathered(key)
        if values is not None:
            cell_data[key] = values.astype(float)

    points = _np.asarray(m.points, dtype=float)
    if dimension is None:
        planar = points.shape[1] == 2 or (p < 3 and points.shape[1] == 3 and not _np.any(points[:, 2]))
        dimension = 2 if planar else 3
    if dimension == 2 and points.shape[1] == 3:
        if _np.any(points[:, 2]):
            raise InvalidMeshError("dimension 2 asked for, but some points have z != 0")
        points = points[:, :2]
    point_data = {}
    for key, values in m.point_data.items():
        values = _np.asarray(values)
        if _np.issubdtype(values.dtype, _np.number):
            point_data[key] = values.astype(float)
    return Mesh(points, cells, regions=regions, point_data=point_data, cell_data=cell_data)
