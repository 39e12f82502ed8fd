// The malformed-file corpus: every reader rejects each file with a ParseError naming the file,
// the line (or byte offset) and the problem, without crashing or allocating what a header claims.
#include <QByteArray>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include <sys/stat.h>
#include <unistd.h>

#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/sample_meshes.h"
#include "test_support.h"

using namespace amesh;

namespace {

QByteArray binary_stl(std::uint32_t declared, int actual_triangles, float poison = 0.0f) {
  QByteArray b(80, ' ');
  b.append(reinterpret_cast<const char*>(&declared), 4);
  for (int t = 0; t < actual_triangles; ++t) {
    float values[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
    if (poison != 0.0f) values[4] = poison;
    b.append(reinterpret_cast<const char*>(values), 48);
    b.append(2, '\0');
  }
  return b;
}

QByteArray binary_ply(std::uint32_t vertices, int vertex_bytes) {
  QByteArray b = "ply\nformat binary_little_endian 1.0\nelement vertex " + QByteArray::number(vertices) +
                 "\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
                 "property list uchar int vertex_indices\nend_header\n";
  b.append(QByteArray(vertex_bytes, '\0'));
  return b;
}

template <class T>
QByteArray raw(T value) {
  return QByteArray(reinterpret_cast<const char*>(&value), sizeof(T));
}
// A binary .msh header (native order, 8-byte size_t).
QByteArray msh_binary_head(const char* version) {
  return QByteArray("$MeshFormat\n") + version + " 1 8\n" + raw<std::int32_t>(1) + "\n$EndMeshFormat\n";
}
// A binary 2.2 node section of one node (tag 1) at (0, y, 0).
QByteArray msh22_binary_node(double y) {
  return QByteArray("$Nodes\n1\n") + raw<std::int32_t>(1) + raw(0.0) + raw(y) + raw(0.0) + "\n$EndNodes\n";
}

const char* const kMsh22Head = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
const char* const kVtkHead = "# vtk DataFile Version 4.2\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n";
const char* const kTet = "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n";

}  // namespace

class TestIoMalformed : public QObject {
  Q_OBJECT
 private slots:
  void rejects_data() {
    QTest::addColumn<QString>("name");  // file name (its extension picks the reader)
    QTest::addColumn<QByteArray>("content");
    QTest::addColumn<QString>("problem");  // a fragment the message must contain
    QTest::addColumn<int>("line");         // expected line; 0: not checked; -1: a byte offset is expected

    // legacy VTK
    QTest::newRow("vtk empty") << "a.vtk" << QByteArray() << "empty" << 0;
    QTest::newRow("vtk not vtk") << "a.vtk" << QByteArray("hello\n") << "not a legacy VTK file" << 1;
    QTest::newRow("vtk truncated points")
        << "a.vtk" << (QByteArray(kVtkHead) + "POINTS 4 double\n0 0 0\n1 0 0\n") << "truncated" << 5;
    QTest::newRow("vtk cut in a point") << "a.vtk" << (QByteArray(kVtkHead) + "POINTS 2 double\n0 0 0 1 0    \n")
                                        << "unexpected end of file" << 6;
    QTest::newRow("vtk nan") << "a.vtk" << (QByteArray(kVtkHead) + "POINTS 1 double\n0 nan 0\n") << "not finite" << 6;
    QTest::newRow("vtk absurd count") << "a.vtk" << (QByteArray(kVtkHead) + "POINTS 1000000000000 double\n0 0 0\n")
                                      << "out of range" << 5;
    QTest::newRow("vtk huge but valid count")
        << "a.vtk" << (QByteArray(kVtkHead) + "POINTS 2000000000 double\n0 0 0\n") << "the header claims" << 5;
    QTest::newRow("vtk index out of range")
        << "a.vtk"
        << (QByteArray(kVtkHead) + "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 7\nCELL_TYPES 1\n5\n")
        << "refers to point 7" << 0;
    QTest::newRow("vtk unknown cell type")
        << "a.vtk"
        << (QByteArray(kVtkHead) + "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n12\n")
        << "VTK cell type 12" << 0;
    QTest::newRow("vtk wrong type count")
        << "a.vtk"
        << (QByteArray(kVtkHead) + "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 2\nCELL_TYPES 2\n5 5\n")
        << "CELL_TYPES lists 2 types for 1 cells" << 9;
    // Issue 12.5: the cell list's size was not checked before allocating ("out of memory", no file).
    QTest::newRow("vtk huge cell list")
        << "a.vtk"
        << (QByteArray(kVtkHead) +
            "POINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 2147483647\n4 0 1 2 3\nCELL_TYPES 1\n10\n")
        << "the header claims 2147483647 cell connectivity" << 7;
    QTest::newRow("vtk huge binary cell list") << "a.vtk"
                                               << QByteArray(
                                                      "# vtk DataFile Version 4.2\nt\nBINARY\nDATASET "
                                                      "UNSTRUCTURED_GRID\nPOINTS 0 double\nCELLS 1 2147483647\n")
                                               << "the header claims 2147483647 cell connectivity" << -1;
    // Found by fuzz_vtk: an integer beyond int64 was converted (undefined behaviour).
    QTest::newRow("vtk integer out of range")
        << "a.vtk"
        << (QByteArray(kVtkHead) +
            "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 5.33333e+113\nCELL_TYPES 1\n5\n")
        << "is out of range" << 0;
    // Found by fuzz_vtk (10-minute run): a region of 2e68 was converted to int (undefined).
    QTest::newRow("vtk region out of range")
        << "a.vtk"
        << (QByteArray(kVtkHead) +
            "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n5\nCELL_DATA 1\nSCALARS region "
            "double 1\nLOOKUP_TABLE default\n2.11111e+68\n")
        << "the region of cell 0 is 2.11111e+68" << 0;
    QTest::newRow("vtk wrong cell count")
        << "a.vtk" << (QByteArray(kVtkHead) + "POINTS 3 double\n0 0 0 1 0 0 0 1 0\nCELLS 2 4\n3 0 1 2\n")
        << "ends after 1 of 2 cells" << 0;

    // Issue 12.8: Gmsh requires node tags > 0.
    QTest::newRow("msh node tag -1") << "a.msh" << (QByteArray(kMsh22Head) + "$Nodes\n1\n-1 0 0 0\n$EndNodes\n")
                                     << "node tag -1 is not positive" << 6;
    QTest::newRow("msh node tag 0") << "a.msh" << (QByteArray(kMsh22Head) + "$Nodes\n1\n0 0 0 0\n$EndNodes\n")
                                    << "node tag 0 is not positive" << 6;
    QTest::newRow("msh41 node tag 0")
        << "a.msh"
        << QByteArray("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1 0 0\n3 1 0 1\n0\n0 0 0\n$EndNodes\n")
        << "node tag 0 is not positive" << 0;

    // VTK XML
    QTest::newRow("vtu empty") << "a.vtu" << QByteArray() << "empty" << 0;
    QTest::newRow("vtu not xml") << "a.vtu" << QByteArray("solid x\n") << "not a VTK XML file" << 1;
    QTest::newRow("vtu absurd count")
        << "a.vtu"
        << QByteArray(
               "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n<Piece "
               "NumberOfPoints=\"1000000000000\" NumberOfCells=\"1\">\n")
        << "claims 1000000000000 points" << 4;
    QTest::newRow("vtu truncated") << "a.vtu"
                                   << QByteArray(
                                          "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" "
                                          "version=\"0.1\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"3\" "
                                          "NumberOfCells=\"1\">\n<Points><DataArray type=\"Float32\" "
                                          "NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1")
                                   << "XML" << 5;

    // (Issue 28: 539 bytes declaring 2147483647 components grew to 16.8 GB in VTK's reader.)
    QTest::newRow("vtu absurd component count")
        << "a.vtu"
        << QByteArray(
               "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n<UnstructuredGrid>\n"
               "<Piece NumberOfPoints=\"3\" NumberOfCells=\"1\">\n<Points><DataArray type=\"Float32\" "
               "NumberOfComponents=\"2147483647\" format=\"ascii\">0 0 0 1 0 0 0 1 0</DataArray></Points>\n")
        << "is not a component count" << 5;

    // Gmsh
    QTest::newRow("msh empty") << "a.msh" << QByteArray() << "empty" << 0;
    QTest::newRow("msh no header") << "a.msh" << QByteArray("$Nodes\n") << "expected '$MeshFormat'" << 1;
    QTest::newRow("msh version") << "a.msh" << QByteArray("$MeshFormat\n3.0 0 8\n$EndMeshFormat\n")
                                 << "version 3 is not supported" << 2;
    QTest::newRow("msh binary no mark") << "a.msh" << QByteArray("$MeshFormat\n4.1 1 8\n")
                                        << "expected the byte-order mark" << -1;
    QTest::newRow("msh binary bad mark") << "a.msh"
                                         << (QByteArray("$MeshFormat\n4.1 1 8\n") + raw<std::int32_t>(2) +
                                             "\n$EndMeshFormat\n")
                                         << "byte-order mark is 2" << -1;
    QTest::newRow("msh binary data size") << "a.msh" << QByteArray("$MeshFormat\n2.2 1 2\n") << "data size 2" << 2;
    QTest::newRow("msh binary nan") << "a.msh" << (msh_binary_head("2.2") + msh22_binary_node(std::nan("")))
                                    << "not finite" << -1;
    QTest::newRow("msh binary truncated nodes")
        << "a.msh" << (msh_binary_head("2.2") + "$Nodes\n2\n" + raw<std::int32_t>(1) + raw(0.0))
        << "the header claims 2 nodes" << 0;
    QTest::newRow("msh binary undefined node") << "a.msh"
                                               << (msh_binary_head("2.2") + msh22_binary_node(0) + "$Elements\n1\n" +
                                                   raw<std::int32_t>(15) + raw<std::int32_t>(1) + raw<std::int32_t>(0) +
                                                   raw<std::int32_t>(1) + raw<std::int32_t>(9) + "\n$EndElements\n")
                                               << "node 9, which is not defined" << -1;
    QTest::newRow("msh binary group overflow") << "a.msh"
                                               << (msh_binary_head("2.2") + msh22_binary_node(0) + "$Elements\n1\n" +
                                                   raw<std::int32_t>(15) + raw<std::int32_t>(5) + raw<std::int32_t>(0) +
                                                   raw<std::int32_t>(1) + raw<std::int32_t>(1) + "\n$EndElements\n")
                                               << "an element group of 5 elements, but 1 remain" << -1;
    QTest::newRow("msh4 binary absurd nodes")
        << "a.msh"
        << (msh_binary_head("4.1") + "$Nodes\n" + raw<std::uint64_t>(1) + raw<std::uint64_t>(1000000000) +
            raw<std::uint64_t>(1) + raw<std::uint64_t>(1000000000) + "\n$EndNodes\n")
        << "the header claims 1000000000 nodes" << -1;
    QTest::newRow("msh4 binary count beyond int")
        << "a.msh" << (msh_binary_head("4.1") + "$Nodes\n" + raw<std::uint64_t>(1ull << 40))
        << "outside [0, 2147483647]" << -1;
    QTest::newRow("msh truncated nodes") << "a.msh" << (QByteArray(kMsh22Head) + "$Nodes\n3\n1 0 0 0\n2 1 0")
                                         << "truncated" << 5;
    QTest::newRow("msh cut in a node") << "a.msh"
                                       << (QByteArray(kMsh22Head) + "$Nodes\n2\n1 0 0 0\n2 1 0                        ")
                                       << "unexpected end of file" << 7;
    QTest::newRow("msh absurd nodes") << "a.msh" << (QByteArray(kMsh22Head) + "$Nodes\n900000000\n1 0 0 0\n")
                                      << "the header claims 900000000 nodes" << 5;
    QTest::newRow("msh undefined node") << "a.msh"
                                        << (QByteArray(kMsh22Head) + kTet +
                                            "$Elements\n1\n1 4 0 1 2 3 9\n$EndElements\n")
                                        << "node 9, which is not defined" << 13;
    QTest::newRow("msh unknown element") << "a.msh"
                                         << (QByteArray(kMsh22Head) + kTet +
                                             "$Elements\n1\n1 99 0 1 2 3\n$EndElements\n")
                                         << "unknown type 99" << 13;
    QTest::newRow("msh hexahedron") << "a.msh"
                                    << (QByteArray(kMsh22Head) + kTet +
                                        "$Elements\n1\n1 5 0 1 2 3 4 1 2 3 4\n$EndElements\n")
                                    << "hexahedron" << 13;
    QTest::newRow("msh nan") << "a.msh" << (QByteArray(kMsh22Head) + "$Nodes\n1\n1 inf 0 0\n$EndNodes\n")
                             << "not finite" << 6;
    QTest::newRow("msh unclosed section") << "a.msh" << (QByteArray(kMsh22Head) + "$PhysicalNames\n1\n3 1 \"x\"\n")
                                          << "not closed by $EndPhysicalNames" << 4;
    QTest::newRow("msh4 block overflow") << "a.msh"
                                         << QByteArray(
                                                "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2 1 2\n3 1 0 "
                                                "3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n")
                                         << "more nodes than the header's 2" << 6;
    QTest::newRow("msh no elements") << "a.msh" << (QByteArray(kMsh22Head) + kTet) << "no $Elements" << 0;

    // TetGen
    QTest::newRow("node truncated") << "a.node" << QByteArray("4 3 0 0\n0 0 0 0\n1 1 0 0\n") << "truncated" << 1;
    QTest::newRow("node cut in a point") << "a.node" << QByteArray("2 3 0 0\n0 0 0 0\n1 1 0                    \n")
                                         << "unexpected end of file" << 3;
    QTest::newRow("node absurd") << "a.node" << QByteArray("2000000000 3 0 0\n0 0 0 0\n")
                                 << "the header claims 2000000000 points" << 1;
    QTest::newRow("node nan") << "a.node" << QByteArray("1 3 0 0\n0 0 NaN 0\n") << "not finite" << 2;
    QTest::newRow("node bad first id") << "a.node" << QByteArray("1 3 0 0\n7 0 0 0\n")
                                       << "first point id must be 0 or 1" << 2;
    QTest::newRow("node dimension") << "a.node" << QByteArray("1 4 0 0\n") << "dimension 4 is out of range" << 1;

    // .poly
    QTest::newRow("poly bad index") << "a.poly"
                                    << QByteArray("3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 9\n")
                                    << "vertex id 9 is out of range" << 8;
    QTest::newRow("poly absurd facets") << "a.poly" << QByteArray("3 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n999999999 0\n")
                                        << "the header claims 999999999 facets" << 5;
    QTest::newRow("poly trailing") << "a.poly" << QByteArray("2 2 0 0\n1 0 0\n2 1 0\n1 0\n1 1 2\n0\n0\nextra\n")
                                   << "unexpected data after the region list" << 8;

    // Medit
    QTest::newRow("mesh index")
        << "a.mesh"
        << QByteArray("MeshVersionFormatted 1\nDimension 3\nVertices\n1\n0 0 0 0\nTetrahedra\n1\n1 2 3 4 0\nEnd\n")
        << "vertex id 2 is out of range" << 8;
    QTest::newRow("mesh absurd") << "a.mesh"
                                 << QByteArray("MeshVersionFormatted 1\nDimension 3\nVertices\n2000000000\n0 0 0 0\n")
                                 << "the header claims 2000000000 vertices" << 4;
    QTest::newRow("mesh keyword") << "a.mesh" << QByteArray("MeshVersionFormatted 1\nDimension 3\nTeapots 3\n")
                                  << "unknown keyword 'Teapots'" << 3;
    QTest::newRow("mesh hexahedra") << "a.mesh"
                                    << QByteArray("MeshVersionFormatted 1\nDimension 3\nVertices\n0\nHexahedra\n0\n")
                                    << "'Hexahedra' are not supported" << 5;
    QTest::newRow("mesh no dimension") << "a.mesh" << QByteArray("MeshVersionFormatted 1\nVertices\n0\n")
                                       << "'Vertices' before 'Dimension'" << 2;

    // OFF
    QTest::newRow("off header") << "a.off" << QByteArray("PLY\n") << "not an OFF file" << 1;
    QTest::newRow("off truncated") << "a.off" << QByteArray("OFF\n3 1 0\n0 0 0\n1 0 0\n") << "unexpected end of file"
                                   << 4;
    QTest::newRow("off index") << "a.off" << QByteArray("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")
                               << "vertex id 3 is out of range" << 6;
    QTest::newRow("off absurd") << "a.off" << QByteArray("OFF\n1000000000 1 0\n0 0 0\n")
                                << "the header claims 1000000000 vertices" << 2;
    QTest::newRow("off nan") << "a.off" << QByteArray("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n") << "not finite"
                             << 4;
    QTest::newRow("off two corners") << "a.off" << QByteArray("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n")
                                     << "has 2 corners" << 6;
    QTest::newRow("off no faces") << "a.off" << QByteArray("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n")
                                  << "no segments, triangles or tetrahedra" << 0;

    // OBJ
    QTest::newRow("obj index") << "a.obj" << QByteArray("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")
                               << "vertex index 4 is out of range" << 4;
    QTest::newRow("obj zero index") << "a.obj" << QByteArray("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")
                                    << "vertex index 0 is out of range" << 4;
    QTest::newRow("obj nan") << "a.obj" << QByteArray("v 0 0 0\nv 1 inf 0\n") << "not finite" << 2;
    QTest::newRow("obj statement") << "a.obj" << QByteArray("v 0 0 0\nteapot 1\n") << "unknown statement 'teapot'" << 2;
    QTest::newRow("obj short face") << "a.obj" << QByteArray("v 0 0 0\nv 1 0 0\nf 1 2\n") << "at least 3 corners" << 3;

    // STL
    QTest::newRow("stl binary truncated") << "a.stl" << binary_stl(5, 2) << "the header claims 5 triangles" << -1;
    QTest::newRow("stl binary absurd") << "a.stl" << binary_stl(4000000000u, 1)
                                       << "the header claims 4000000000 triangles" << -1;
    QTest::newRow("stl binary nan") << "a.stl" << binary_stl(1, 1, std::numeric_limits<float>::quiet_NaN())
                                    << "not finite" << -1;
    QTest::newRow("stl short") << "a.stl" << QByteArray("abc") << "84-byte header" << -1;
    QTest::newRow("stl ascii no endloop") << "a.stl"
                                          << QByteArray(
                                                 "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 "
                                                 "0\nvertex 0 1 0\nendfacet\nendsolid\n")
                                          << "expected 'endloop'" << 7;
    QTest::newRow("stl ascii nan") << "a.stl"
                                   << QByteArray(
                                          "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 nan 0\n")
                                   << "not finite" << 5;

    // PLY
    QTest::newRow("ply magic") << "a.ply" << QByteArray("plx\n") << "not a PLY file" << 1;
    QTest::newRow("ply no end_header") << "a.ply" << QByteArray("ply\nformat ascii 1.0\nelement vertex 1\n")
                                       << "no 'end_header'" << 3;
    QTest::newRow("ply binary truncated") << "a.ply" << binary_ply(3, 20) << "the header claims 3 vertex" << -1;
    QTest::newRow("ply binary absurd") << "a.ply" << binary_ply(2000000000u, 12)
                                       << "the header claims 2000000000 vertex" << -1;
    QTest::newRow("ply ascii index")
        << "a.ply"
        << QByteArray(
               "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n")
        << "vertex index 5 is out of range" << 13;
    QTest::newRow("ply ascii nan") << "a.ply"
                                   << QByteArray(
                                          "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float "
                                          "y\nproperty float z\nend_header\n0 nan 0\n")
                                   << "not finite" << 8;
    // The adversarial pass of session 16: numbers and names in messages stay short and printable.
    QTest::newRow("vtk id 1e308") << "a.vtk"
                                  << (QByteArray(kVtkHead) +
                                      "POINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 1e308\n"
                                      "CELL_TYPES 1\n10\n")
                                  << "cell connectivity: 1e+308 is out of range" << 0;
    QTest::newRow("msh raw section name")
        << "a.msh" << (QByteArray(kMsh22Head) + "$" + QByteArray(100, '\xff') + "\n1 2\n") << "section $\\xff\\xff"
        << 0;
    QTest::newRow("ply bad type") << "a.ply"
                                  << QByteArray("ply\nformat ascii 1.0\nelement vertex 1\nproperty quaternion x\n")
                                  << "unknown property type" << 4;
  }

  void rejects() {
    QFETCH(QString, name);
    QFETCH(QByteArray, content);
    QFETCH(QString, problem);
    QFETCH(int, line);
    test::TempDir dir;
    const std::string path = dir.file(name.toStdString());
    {
      std::ofstream out(path, std::ios::binary);
      out.write(content.constData(), content.size());
    }
    if (name.endsWith(".node")) {
      std::ofstream ele(dir.file(name.chopped(5).toStdString() + ".ele"));  // the reader needs a cell file
      ele << "0 4 0\n";
    }
    try {
      (void)io::read_mesh(path);
      QFAIL("the reader accepted a malformed file");
    } catch (const ParseError& e) {
      const QString message = QString::fromStdString(e.what());
      QVERIFY2(message.startsWith(QString::fromStdString(path)),
               qPrintable("message does not name the file: " + message));
      QVERIFY2(message.contains(problem), qPrintable("message lacks '" + problem + "': " + message));
      QVERIFY2(message.size() < 400 + path.size(), qPrintable("a long message: " + message));
      if (line > 0) QVERIFY2(e.line() == line, qPrintable(QString("line %1 expected: ").arg(line) + message));
      if (line < 0) QVERIFY2(e.byte_offset() >= 0, qPrintable("no byte offset: " + message));
    } catch (const std::exception& e) {
      QFAIL(qPrintable(QString("wrong exception type: ") + e.what()));
    }
  }

  void sibling_files_must_exist() {
    test::TempDir dir;
    {
      std::ofstream out(dir.file("only.ele"));
      out << "1 4 0\n1 1 2 3 4\n";
    }
    QVERIFY_THROWS_EXCEPTION(FileError, io::read_mesh(dir.file("only.ele")));
    {
      std::ofstream out(dir.file("lonely.node"));
      out << "1 3 0 0\n1 0 0 0\n";
    }
    QVERIFY_THROWS_EXCEPTION(FileError, io::read_mesh(dir.file("lonely.node")));
  }

  // A cell that repeats a vertex is refused by name (issue 28: it made the engine worker spin).
  void degenerate_cells_are_refused() {
    test::TempDir dir;
    const std::string path = dir.file("repeat.vtk");
    {
      std::ofstream out(path);
      out << kVtkHead << "POINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
          << "CELLS 2 10\n4 0 1 2 3\n4 0 1 2 0\nCELL_TYPES 2\n10\n10\n";
    }
    try {
      (void)io::read_mesh(path);
      QFAIL("a cell with a repeated vertex was accepted");
    } catch (const Error& e) {
      const QString message = QString::fromStdString(e.what());
      QVERIFY2(message.contains("cell 1") && message.contains("vertex 0 twice"), qPrintable(message));
    }
    Mesh m;
    m.dimension = 2;
    m.cell_dimension = 2;
    m.points = {0, 0, 1, 0, 0, 1};
    m.cells = {0, 1, 1};
    QVERIFY_THROWS_EXCEPTION(InvalidMeshError, validate(m));
  }

  // Deep XML nesting is refused before VTK's recursive parser sees it (issue 28: 150,000 nested
  // elements overflowed the stack in VTK's element destructor).
  void deep_xml_nesting_is_refused() {
    test::TempDir dir;
    const std::string path = dir.file("deep.vtu");
    {
      std::ofstream out(path);
      out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\">\n";
      for (int k = 0; k < 150000; ++k) out << "<a>";
      for (int k = 0; k < 150000; ++k) out << "</a>";
      out << "\n</VTKFile>\n";
    }
    try {
      (void)io::read_mesh(path);
      QFAIL("deep nesting was accepted");
    } catch (const ParseError& e) {
      QVERIFY2(QString(e.what()).contains("nested more than"), e.what());
      QCOMPARE(e.line(), std::int64_t{3});  // (where the nesting begins)
    }
  }

  // Component counts are checked wherever they stand, not in the first 64 KiB only.
  void late_component_counts_are_refused() {
    test::TempDir dir;
    const std::string path = dir.file("late.vtu");
    {
      std::ofstream out(path);
      out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\">\n<UnstructuredGrid>\n"
          << "<Piece NumberOfPoints=\"30000\" NumberOfCells=\"1\">\n<Points><DataArray type=\"Float64\" "
          << "NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (int k = 0; k < 30000; ++k) out << "0 0 0\n";
      out << "</DataArray></Points>\n<PointData><DataArray type=\"Float32\" Name=\"a>b\" "
          << "NumberOfComponents=\"2147483647\" format=\"ascii\">0</DataArray></PointData>\n";
    }
    try {
      (void)io::read_mesh(path);
      QFAIL("an absurd component count after 64 KiB was accepted");
    } catch (const ParseError& e) {
      QVERIFY2(QString(e.what()).contains("is not a component count"), e.what());
    }
  }

  // Surface meshes keep a facet whose corners weld into one (CAD exports have them; its quality is
  // 0); only space-filling cells that repeat a vertex are refused.
  void collapsed_surface_facets_are_read() {
    test::TempDir dir;
    const std::string path = dir.file("collapsed.stl");
    {
      std::ofstream out(path);
      out << "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
          << "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 0 0\nendloop\nendfacet\n"
          << "endsolid s\n";
    }
    const Mesh m = io::read_mesh(path);
    QCOMPARE(m.cell_count(), std::size_t{2});
  }

  // A PLY header with 100,000 properties is read in linear time (issue 28: 13-17 s, a quadratic
  // search for each attribute's name), and a name given twice is set twice, the later one kept.
  void wide_ply_headers_are_read() {
    test::TempDir dir;
    const std::string path = dir.file("wide.ply");
    constexpr int kProperties = 100000;
    {
      std::ofstream out(path);
      out << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
      for (int k = 0; k < kProperties; ++k) out << "property float p" << k << '\n';
      out << "property float p7\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
      for (int v = 0; v < 3; ++v) {
        out << (v == 1 ? 1 : 0) << ' ' << (v == 2 ? 1 : 0) << " 0";
        for (int k = 0; k <= kProperties; ++k) out << ' ' << (k == kProperties ? 9 : 1);
        out << '\n';
      }
      out << "3 0 1 2\n";
    }
    const Mesh m = io::read_mesh(path);
    QCOMPARE(m.vertex_attributes.size(), std::size_t{kProperties});
    const Attribute* p7 = m.find_vertex_attribute("p7");
    QVERIFY(p7 && p7->values.size() == 3 && p7->values[0] == 9.0);  // (the later p7)
    QCOMPARE(m.vertex_attributes[7].name, std::string("p7"));       // (in the first one's place)
  }

  // Devices and pipes behind a mesh or image name are refused before any read (issue 28: /dev/zero
  // read until memory ran out, a FIFO blocked forever).
  void non_regular_files_are_refused() {
    test::TempDir dir;
    const std::string zero = dir.file("zero.off"), fifo = dir.file("pipe.stl");
    QVERIFY(::symlink("/dev/zero", zero.c_str()) == 0);
    QVERIFY(::mkfifo(fifo.c_str(), 0600) == 0);
    for (const std::string& path : {zero, fifo}) {
      try {
        (void)io::read_mesh(path);
        QFAIL("a non-regular file was read");
      } catch (const FileError& e) {
        QVERIFY2(QString(e.what()).contains("not a regular file"), e.what());
      }
      try {
        (void)io::read_poly(path);
        QFAIL("a non-regular file was read as a PLC");
      } catch (const FileError& e) {
        QVERIFY2(QString(e.what()).contains("not a regular file"), e.what());
      }
    }
  }

  void plc_is_not_a_mesh() {
    AMESH_REQUIRE_SHARED_DATA();
    try {
      (void)io::read_mesh(test::shared_file("meshes/tet/example.poly"));
      QFAIL("a PLC with polygonal facets was read as a mesh");
    } catch (const ParseError& e) {
      QVERIFY(QString(e.what()).contains("is a PLC, not a surface mesh"));
    }
  }

  // Issue 28.14: bytes from a file that reach a message are printable (an escape sequence, a NUL
  // that would cut a C string short); a format that cannot hold the mesh names the file.
  void messages_are_printable_and_name_the_file() {
    test::TempDir dir;
    const std::string path = dir.file("ctl.vtk");
    {
      std::ofstream f(path, std::ios::binary);
      f << "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 1 double\n0 0 0\n";
      f << "BOGUS" << '\x1b' << "[31m" << '\0' << "x\n";
    }
    try {
      (void)io::read_mesh(path);
      QFAIL("an unknown section was read");
    } catch (const ParseError& e) {
      const std::string what = e.what();
      QVERIFY2(what.find("BOGUS\\x1b[31m\\x00x'") != std::string::npos, e.what());
      for (const char c : what) QVERIFY(static_cast<unsigned char>(c) >= 0x20 || c == '\n' || c == '\t');
    }
    QVERIFY(std::string(Error(std::string("a\0b\rc", 5)).what()) == "a\\x00b\\x0dc");
    try {
      io::write_mesh(box_tetrahedra({}), dir.file("box.off"));
      QFAIL("tetrahedra were written as OFF");
    } catch (const InvalidArgumentError& e) {
      QVERIFY2(QString(e.what()).contains("box.off: OFF cannot hold tetrahedra"), e.what());
    }
    // A mesh in R^2 is named in R^2 (it was named after its lifting, "segments in R^3").
    Mesh segments;
    segments.dimension = 2;
    segments.cell_dimension = 1;
    segments.points = {0, 0, 1, 0};
    segments.cells = {0, 1};
    for (const char* name : {"s.off", "s.ply", "s.stl", "s.obj"}) {
      try {
        io::write_mesh(segments, dir.file(name));
        QFAIL("segments were written as a surface");
      } catch (const InvalidArgumentError& e) {
        QVERIFY2(QString(e.what()).contains("cannot hold segments in R^2"), e.what());
      }
    }
  }
};

QTEST_APPLESS_MAIN(TestIoMalformed)
#include "test_io_malformed.moc"
