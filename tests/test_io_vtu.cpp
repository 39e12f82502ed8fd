// The .vtu reader against what VTK's own parser would trust: compression headers, block tables,
// offsets, encodings and region ids are checked before VTK reads.
// (Split from test_io_roundtrip.)
#include <QElapsedTimer>
#include <QtTest>

#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkCellData.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cctype>
#include <cstring>
#include <fstream>

#include "core/errors.h"
#include "core/io/mesh_io.h"
#include "core/io/vtk_grid.h"
#include "core/sample_meshes.h"
#include "test_support.h"

using namespace amesh;

class TestIoVtu : public QObject {
  Q_OBJECT
 private slots:
  // Found by fuzz_vtu: a compressed array whose header claims two billion blocks made VTK's reader
  // allocate 8.6 GB for a 3 KB file; now refused before VTK reads.
  void vtu_with_an_absurd_compression_header_is_refused() {
    test::TempDir dir;
    const std::string path = dir.file("box.vtu");
    io::write_mesh(box_tetrahedra({}), path);
    std::string bytes = test::file_bytes(path);
    const std::size_t appended = bytes.find("<AppendedData");
    QVERIFY(appended != std::string::npos);
    const std::size_t start = bytes.find('_', appended) + 1;
    bytes.replace(start, 8, "////////");  // the first header word: 0xffffffff blocks
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    try {
      io::read_mesh(path);
      QFAIL("read a file claiming four billion compressed blocks");
    } catch (const ParseError& e) {
      QVERIFY2(std::string(e.what()).find("blocks") != std::string::npos, e.what());
    }
  }

  // fuzz_vtu's 10-minute run on the plugin: a compressed array whose header claims no blocks but a
  // last block of 648 bytes made VTK's parser read a null block table (a segfault in
  // vtkXMLDataParser::ReadBlock, the CLI exited 139); now refused before VTK reads.
  void vtu_with_no_blocks_but_a_last_block_is_refused() {
    test::TempDir dir;
    const std::string path = dir.file("box.vtu");
    io::write_mesh(box_tetrahedra({}), path);
    std::string bytes = test::file_bytes(path);
    const std::size_t start = bytes.find('_', bytes.find("<AppendedData")) + 1;
    QCOMPARE(bytes.substr(start, 4), std::string("AQAA"));  // base64 of the header (1 block, ...)
    bytes.replace(start, 16, "AAAAAACAAACIAgAA");           // base64 of (0, 32768, 648)
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    try {
      io::read_mesh(path);
      QFAIL("read a file whose array has no blocks but a last block");
    } catch (const ParseError& e) {
      QVERIFY2(std::string(e.what()).find("claims no blocks but a last block of 648 bytes") != std::string::npos,
               e.what());
    }
  }

  // fuzz_vtu: `offset =" 625"` (spaces around '=' and in the value, which VTK accepts) escaped the
  // header check, so VTK built the table of blocks that array's header claimed (12 s).
  void vtu_offsets_are_checked_however_they_are_written() {
    test::TempDir dir;
    const std::string path = dir.file("box.vtu");
    io::write_mesh(box_tetrahedra({}), path);
    std::string bytes = test::file_bytes(path);
    const std::size_t start = bytes.find('_', bytes.find("<AppendedData")) + 1;
    bytes.replace(start, 8, "////////");  // the first array's header: 0xffffffff blocks
    const std::size_t first = bytes.find("offset=\"0\"");
    QVERIFY(first != std::string::npos);
    bytes.replace(first, 10, "offset =\" 0\"");
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    try {
      io::read_mesh(path);
      QFAIL("read a file claiming four billion compressed blocks behind a spaced offset");
    } catch (const ParseError& e) {
      QVERIFY2(std::string(e.what()).find("blocks") != std::string::npos, e.what());
    }
    // The other quote inside the value (fuzz_vtu's slow unit: 3 s and 1.6 GB for 2 KB).
    bytes.replace(bytes.find("offset =\" 0\""), 12, "offset=\"0'\"  ");
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    try {
      io::read_mesh(path);
      QFAIL("read a file claiming four billion compressed blocks behind offset=\"0'\"");
    } catch (const ParseError& e) {
      QVERIFY2(std::string(e.what()).find("blocks") != std::string::npos, e.what());
    }
    bytes.replace(bytes.find("offset=\"0'\"  "), 12, "offset=\"-1\" ");
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    QVERIFY_THROWS_EXCEPTION(ParseError, io::read_mesh(path));
  }

  // As in legacy VTK (fuzz_vtk): a region array of doubles with 1e68 in it was converted to int.
  void vtu_region_out_of_range_is_refused() {
    test::TempDir dir;
    const std::string path = dir.file("regions.vtu");
    auto grid = io::mesh_to_grid(box_tetrahedra({}));
    vtkNew<vtkDoubleArray> regions;
    regions->SetName("region");
    regions->SetNumberOfTuples(grid->GetNumberOfCells());
    regions->Fill(1.0);
    regions->SetValue(3, 1e68);
    grid->GetCellData()->RemoveArray("region");
    grid->GetCellData()->AddArray(regions);
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(path.c_str());
    writer->SetInputData(grid);
    QVERIFY(writer->Write() == 1);
    try {
      io::read_mesh(path);
      QFAIL("read a region id of 1e68");
    } catch (const ParseError& e) {
      QVERIFY2(std::string(e.what()).find("region of cell 3") != std::string::npos, e.what());
    }
  }

  // The adversarial pass of session 16: a second CellData array of the same name crashed VTK's
  // reader (SIGSEGV); it is refused before VTK reads the file.
  void vtu_with_two_cell_arrays_of_one_name_is_refused() {
    test::TempDir dir;
    const std::string good = dir.file("good.vtu"), bad = dir.file("bad.vtu");
    const Mesh box = box_tetrahedra({});
    io::write_mesh(box, good, io::MeshFormat::Vtu);
    QCOMPARE(io::read_mesh(good).cell_count(), box.cell_count());
    std::ifstream in(good, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto cell_data = text.find("<CellData");
    QVERIFY(cell_data != std::string::npos);
    const auto start = text.find("<DataArray", cell_data);
    const auto end = text.find("/>", start) + 2;  // (appended arrays are empty elements)
    QVERIFY(text.substr(start, end - start).find("Name=\"region\"") != std::string::npos);
    text.insert(end, "\n" + text.substr(start, end - start));
    std::ofstream(bad, std::ios::binary) << text;
    try {
      io::read_mesh(bad);
      QFAIL("read two cell arrays of one name");
    } catch (const ParseError& e) {
      QVERIFY2(
          std::string(e.what()).find("two DataArrays named \"region\" in one <CellData> section") != std::string::npos,
          e.what());
    }
  }

  // fuzz_vtu (10-minute run): encoding="base80" made VTK read the base64 text as raw headers and
  // spend 36 s and gigabytes on a 2 KB file; an encoding other than raw or base64 is refused.
  void vtu_with_an_unknown_encoding_is_refused() {
    test::TempDir dir;
    const std::string path = dir.file("box.vtu");
    io::write_mesh(box_tetrahedra({}), path);
    std::string bytes = test::file_bytes(path);
    const std::size_t at = bytes.find("encoding=\"");
    QVERIFY(at != std::string::npos);
    const std::size_t end = bytes.find('"', at + 10);
    bytes.replace(at + 10, end - at - 10, "base80");
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    QElapsedTimer t;
    t.start();
    try {
      io::read_mesh(path);
      QFAIL("read a file with encoding base80");
    } catch (const ParseError& e) {
      QVERIFY2(std::string(e.what()).find("base80") != std::string::npos, e.what());
    }
    QVERIFY(t.elapsed() < 5000);
    // fuzz_vtu (10-minute run on the fixed code): appended data without its leading '_' took 25 s.
    {
      std::string unmarked = bytes;
      unmarked.replace(unmarked.find("encoding=\"base80\""), 17, "encoding=\"base64\"");
      const std::size_t mark = unmarked.find('_', unmarked.find("<AppendedData"));
      unmarked.erase(mark, 1);
      std::ofstream(path, std::ios::binary | std::ios::trunc) << unmarked;
      QElapsedTimer u;
      u.start();
      try {
        io::read_mesh(path);
        QFAIL("read appended data without its '_'");
      } catch (const ParseError& e) {
        QVERIFY2(std::string(e.what()).find("does not begin with '_'") != std::string::npos, e.what());
      }
      QVERIFY(u.elapsed() < 5000);
    }
    // XML allows either quote and spaces around '=': such a file is read, not refused.
    bytes.replace(bytes.find("encoding=\"base80\""), 17, "encoding = 'base64'");
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    QCOMPARE(io::read_mesh(path).cell_count(), box_tetrahedra({}).cell_count());
  }

  // fuzz_vtu: the same claim in an array written inline (format="binary", base64 text with its
  // own header) made VTK's reader spend seconds and gigabytes; VTK's own inline compressed files
  // still read.
  void vtu_inline_compressed_arrays_are_checked_too() {
    test::TempDir dir;
    const std::string path = dir.file("inline.vtu");
    const Mesh box = box_tetrahedra({});
    {
      vtkNew<vtkXMLUnstructuredGridWriter> writer;
      writer->SetFileName(path.c_str());
      writer->SetInputData(io::mesh_to_grid(box));
      writer->SetDataModeToBinary();
      writer->SetCompressorTypeToZLib();
      QVERIFY(writer->Write() == 1);
    }
    std::string bytes = test::file_bytes(path);
    QVERIFY(bytes.find("<AppendedData") == std::string::npos && bytes.find("format=\"binary\"") != std::string::npos);
    QCOMPARE(io::read_mesh(path).cell_count(), box.cell_count());
    std::size_t start = bytes.find('>', bytes.find("format=\"binary\"")) + 1;
    while (std::isspace(static_cast<unsigned char>(bytes[start]))) ++start;
    bytes.replace(start, 8, "////////");  // the first header word: 0xffffffff blocks
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    try {
      io::read_mesh(path);
      QFAIL("read an inline array claiming four billion compressed blocks");
    } catch (const ParseError& e) {
      QVERIFY2(std::string(e.what()).find("blocks") != std::string::npos &&
                   std::string(e.what()).find("inline") != std::string::npos,
               e.what());
    }
    // An empty appended section beside the inline arrays does not switch the check off.
    bytes.insert(bytes.rfind("</VTKFile>"), "  <AppendedData encoding=\"raw\">_</AppendedData>\n");
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    QVERIFY_THROWS_EXCEPTION(ParseError, io::read_mesh(path));
  }
};

QTEST_APPLESS_MAIN(TestIoVtu)
#include "test_io_vtu.moc"
