// The 3D image readers (core/io/volume_io.h): every format with its spacing and origin, both byte
// orders, gzip and zlib data, 4D frames, a folder of slices, the shared CT volumes, malformed
// files (each a ParseError naming the file, nothing allocated for what a header claims), and
// `amesh info` on a volume.
#include <QProcess>

#include <zlib.h>

#include <cstring>
#include <fstream>

#include "core/errors.h"
#include "core/io/image_io.h"
#include "core/io/volume_io.h"
#include "core/volume/volume.h"
#include "test_support.h"

using namespace amesh;
using volume::Volume;
using volume::VoxelType;

namespace {

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

std::string gzip(const std::string& bytes, bool zlib_header = false) {
  z_stream z{};
  deflateInit2(&z, 6, Z_DEFLATED, zlib_header ? 15 : 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, static_cast<uLong>(bytes.size())), '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = static_cast<uInt>(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// A 5 x 4 x 3 volume with value 100 k + 10 j + i (fits 8 bits up to 234).
Volume pattern(VoxelType type) {
  Volume v = volume::make_volume({5, 4, 3}, type);
  for (std::int64_t k = 0; k < 3; ++k)
    for (std::int64_t j = 0; j < 4; ++j)
      for (std::int64_t i = 0; i < 5; ++i)
        volume::set_voxel(v, v.index(i, j, k), static_cast<double>(100 * k + 10 * j + i));
  v.spacing = {0.5, 1.25, 2.0};
  v.origin = {1.0, -2.0, 3.5};
  return v;
}

void check_pattern(const Volume& v) {
  QCOMPARE(v.dims, (std::array<std::int64_t, 3>{5, 4, 3}));
  QVERIFY(v.consistent());
  for (std::int64_t k = 0; k < 3; ++k)
    for (std::int64_t j = 0; j < 4; ++j)
      for (std::int64_t i = 0; i < 5; ++i) QCOMPARE(v.at(i, j, k), static_cast<double>(100 * k + 10 * j + i));
}

template <class T>
void put(std::string& h, std::size_t at, T value, bool big = false) {
  auto* b = reinterpret_cast<unsigned char*>(&value);
  if (big) std::reverse(b, b + sizeof(T));
  std::memcpy(h.data() + at, b, sizeof(T));
}

// A NIfTI-1 file (.nii): the 348-byte header, 4 bytes of extension flag, then the voxels.
std::string nifti(const Volume& v, std::int16_t datatype, std::int16_t frames = 1, bool big = false) {
  std::string h(352, '\0');
  put<std::int32_t>(h, 0, 348, big);
  put<std::int16_t>(h, 40, frames > 1 ? 4 : 3, big);
  for (int k = 0; k < 3; ++k)
    put<std::int16_t>(h, 42 + 2 * static_cast<std::size_t>(k),
                      static_cast<std::int16_t>(v.dims[static_cast<std::size_t>(k)]), big);
  put<std::int16_t>(h, 48, frames, big);
  put<std::int16_t>(h, 70, datatype, big);
  put<std::int16_t>(h, 72, static_cast<std::int16_t>(8 * volume::voxel_bytes(v.type)), big);
  for (int k = 0; k < 3; ++k)
    put<float>(h, 80 + 4 * static_cast<std::size_t>(k), static_cast<float>(v.spacing[static_cast<std::size_t>(k)]),
               big);
  put<float>(h, 108, 352.0f, big);
  put<std::int16_t>(h, 252, 1, big);
  for (int k = 0; k < 3; ++k)
    put<float>(h, 268 + 4 * static_cast<std::size_t>(k), static_cast<float>(v.origin[static_cast<std::size_t>(k)]),
               big);
  std::memcpy(h.data() + 344, "n+1", 4);
  std::string data;
  for (int f = 0; f < frames; ++f) {
    std::string frame(reinterpret_cast<const char*>(v.bytes.data()), v.bytes.size());
    if (f > 0)  // later frames: every value + 1000 * f (16-bit types)
      for (std::size_t i = 0; i < v.voxel_count(); ++i) {
        std::uint16_t x;
        std::memcpy(&x, frame.data() + 2 * i, 2);
        x = static_cast<std::uint16_t>(x + 1000 * f);
        std::memcpy(frame.data() + 2 * i, &x, 2);
      }
    if (big) {
      const std::size_t w = volume::voxel_bytes(v.type);
      for (std::size_t i = 0; i < frame.size(); i += w)
        std::reverse(frame.begin() + static_cast<std::ptrdiff_t>(i),
                     frame.begin() + static_cast<std::ptrdiff_t>(i + w));
    }
    data += frame;
  }
  return h + data;
}

std::string raw(const Volume& v) { return std::string(reinterpret_cast<const char*>(v.bytes.data()), v.bytes.size()); }

// The ParseError of reading `path`, its message checked to name the file and contain `words`.
void expect_refused(const std::string& path, const std::string& words, const io::VolumeReadOptions& options = {}) {
  try {
    (void)io::read_volume(path, options);
    QFAIL(("accepted: " + path).c_str());
  } catch (const ParseError& e) {
    const std::string what = e.what();
    QVERIFY2(what.find(path) != std::string::npos, what.c_str());
    QVERIFY2(what.find(words) != std::string::npos, (what + "  [expected: " + words + "]").c_str());
    QVERIFY2(what.size() < 400, what.c_str());
  }
}

}  // namespace

class TestVolumeIo : public QObject {
  Q_OBJECT

 private slots:
  void inr_round_trip_every_type_and_gzip() {
    test::TempDir dir;
    for (const VoxelType t :
         {VoxelType::U8, VoxelType::I16, VoxelType::U16, VoxelType::I32, VoxelType::F32, VoxelType::F64}) {
      for (const char* name : {"v.inr", "v.inr.gz"}) {
        const Volume v = pattern(t);
        const std::string path = dir.file(name);
        io::write_inr(v, path);
        const Volume back = io::read_volume(path);
        QCOMPARE(back.type, t);
        QCOMPARE(back.spacing, v.spacing);
        QCOMPARE(back.origin, v.origin);
        check_pattern(back);
        QVERIFY(back.bytes == v.bytes);
      }
    }
    // --spacing overrides the header's.
    io::write_inr(pattern(VoxelType::U8), dir.file("s.inr"));
    QCOMPARE(io::read_volume(dir.file("s.inr"), {std::array<double, 3>{2, 3, 4}, {}}).spacing,
             (std::array<double, 3>{2, 3, 4}));
  }

  void inr_big_endian() {
    test::TempDir dir;
    const Volume v = pattern(VoxelType::U16);
    std::string header =
        "#INRIMAGE-4#{\nXDIM=5\nYDIM=4\nZDIM=3\nVDIM=1\nTYPE=unsigned fixed\nPIXSIZE=16 "
        "bits\nCPU=sun\nVX=1\nVY=1\nVZ=1\n";
    header += std::string(256 - header.size() - 4, '\n') + "##}\n";
    std::string data = raw(v);
    for (std::size_t i = 0; i < data.size(); i += 2) std::swap(data[i], data[i + 1]);
    write_bytes(dir.file("big.inr"), header + data);
    check_pattern(io::read_volume(dir.file("big.inr")));
  }

  void nifti_types_orders_frames_gzip() {
    test::TempDir dir;
    const Volume v = pattern(VoxelType::U16);
    write_bytes(dir.file("a.nii"), nifti(v, 512));
    Volume back = io::read_volume(dir.file("a.nii"));
    QCOMPARE(back.type, VoxelType::U16);
    check_pattern(back);
    QCOMPARE(back.spacing, v.spacing);
    QCOMPARE(back.origin, v.origin);
    write_bytes(dir.file("big.nii"), nifti(v, 512, 1, true));
    check_pattern(io::read_volume(dir.file("big.nii")));
    write_bytes(dir.file("a.nii.gz"), gzip(nifti(v, 512)));
    check_pattern(io::read_volume(dir.file("a.nii.gz")));
    // 4D: a frame must be chosen; frame 1 holds every value + 1000.
    write_bytes(dir.file("t.nii"), nifti(v, 512, 2));
    expect_refused(dir.file("t.nii"), "a 4D image with 2 frames");
    expect_refused(dir.file("t.nii"), "frame 2 does not exist", {{}, 2});
    back = io::read_volume(dir.file("t.nii"), {{}, 1});
    QCOMPARE(back.at(3, 2, 1), 1000.0 + 123.0);
    // Scaled values become float32.
    std::string scaled = nifti(v, 512);
    put<float>(scaled, 112, 0.5f);
    put<float>(scaled, 116, 10.0f);
    write_bytes(dir.file("scaled.nii"), scaled);
    back = io::read_volume(dir.file("scaled.nii"));
    QCOMPARE(back.type, VoxelType::F32);
    QCOMPARE(back.at(3, 2, 1), 0.5 * 123 + 10);
  }

  void metaimage_local_detached_compressed() {
    test::TempDir dir;
    const Volume v = pattern(VoxelType::I16);
    const std::string head =
        "ObjectType = Image\nNDims = 3\nDimSize = 5 4 3\nElementSpacing = 0.5 1.25 2\n"
        "Offset = 1 -2 3.5\nElementType = MET_SHORT\nBinaryDataByteOrderMSB = False\n";
    write_bytes(dir.file("a.mha"), head + "ElementDataFile = LOCAL\n" + raw(v));
    Volume back = io::read_volume(dir.file("a.mha"));
    check_pattern(back);
    QCOMPARE(back.spacing, v.spacing);
    QCOMPARE(back.origin, v.origin);
    write_bytes(dir.file("b.raw"), raw(v));
    write_bytes(dir.file("b.mhd"), head + "ElementDataFile = b.raw\n");
    check_pattern(io::read_volume(dir.file("b.mhd")));
    write_bytes(dir.file("c.mha"), head + "CompressedData = True\nElementDataFile = LOCAL\n" + gzip(raw(v), true));
    check_pattern(io::read_volume(dir.file("c.mha")));
    write_bytes(dir.file("d.mhd"), head + "ElementDataFile = missing.raw\n");
    try {
      (void)io::read_volume(dir.file("d.mhd"));
      QFAIL("a missing data file was accepted");
    } catch (const FileError& e) {
      QVERIFY2(std::string(e.what()).find("missing.raw") != std::string::npos, e.what());
    }
  }

  // The files' turned axes: NIfTI's qform (a quaternion, qfac) and sform (scaled directions),
  // NRRD's space directions and MetaImage's TransformMatrix, each read as the same direction
  // matrix (x axis -> world +y, y axis -> world -x); shears refused with the file named.
  void orientation_of_each_format() {
    test::TempDir dir;
    const Volume v = pattern(VoxelType::U16);
    const std::array<double, 9> turned{0, -1, 0, 1, 0, 0, 0, 0, 1};
    auto near = [](const std::array<double, 9>& a, const std::array<double, 9>& b) {
      for (std::size_t k = 0; k < 9; ++k)
        if (std::abs(a[k] - b[k]) > 1e-6) return false;
      return true;
    };
    // qform: 90 degrees about z (b = c = 0, d = sin 45).
    std::string q = nifti(v, 512);
    put<float>(q, 264, static_cast<float>(std::sqrt(0.5)));
    write_bytes(dir.file("q.nii"), q);
    Volume back = io::read_volume(dir.file("q.nii"));
    check_pattern(back);
    QVERIFY(near(back.direction, turned));
    QVERIFY(!back.axis_aligned());
    QCOMPARE(back.origin, v.origin);
    put<float>(q, 76, -1.0f);  // qfac -1: the z axis reflected
    write_bytes(dir.file("qfac.nii"), q);
    QVERIFY(near(io::read_volume(dir.file("qfac.nii")).direction, {0, -1, 0, 1, 0, 0, 0, 0, -1}));
    // An untouched qform (all zero) is the identity, exactly.
    write_bytes(dir.file("plain.nii"), nifti(v, 512));
    QVERIFY(io::read_volume(dir.file("plain.nii")).axis_aligned());
    // sform: rows srow_x, srow_y, srow_z; axis x = (0, 0.5, 0), y = (-1.25, 0, 0), z = (0, 0, 2).
    std::string s = nifti(v, 512);
    put<std::int16_t>(s, 254, 1);
    const float rows[3][4] = {{0, -1.25f, 0, 7}, {0.5f, 0, 0, 8}, {0, 0, 2, 9}};
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t c = 0; c < 4; ++c) put<float>(s, 280 + 16 * r + 4 * c, rows[r][c]);
    write_bytes(dir.file("s.nii"), s);
    back = io::read_volume(dir.file("s.nii"));
    QVERIFY(near(back.direction, turned));
    QCOMPARE(back.spacing, v.spacing);
    QCOMPARE(back.origin, (std::array<double, 3>{7, 8, 9}));
    // A sheared sform: the qform is used instead; without one, refused.
    put<float>(s, 280 + 8, 0.3f);  // axis z gains an x part
    write_bytes(dir.file("shear.nii"), s);
    QCOMPARE(io::read_volume(dir.file("shear.nii")).origin, v.origin);  // the qform's
    put<std::int16_t>(s, 252, 0);
    write_bytes(dir.file("shear0.nii"), s);
    expect_refused(dir.file("shear0.nii"), "not orthogonal");
    // NRRD.
    const std::string nrrd_head =
        "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 5 4 3\n"
        "space directions: (0,0.5,0) (-1.25,0,0) (0,0,2)\nspace origin: (1,-2,3.5)\nendian: little\n"
        "encoding: raw\n\n";
    write_bytes(dir.file("t.nrrd"), nrrd_head + raw(v));
    back = io::read_volume(dir.file("t.nrrd"));
    check_pattern(back);
    QVERIFY(near(back.direction, turned));
    QCOMPARE(back.spacing, v.spacing);
    write_bytes(dir.file("tz.nrrd"),
                "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 5 4 3\n"
                "space directions: (0.5,0,0) (0,0,0) (0,0,2)\nencoding: raw\n\n" +
                    raw(v));
    expect_refused(dir.file("tz.nrrd"), "no length");
    // MetaImage: row a is axis a's direction.
    const std::string mha_head =
        "ObjectType = Image\nNDims = 3\nDimSize = 5 4 3\nElementSpacing = 0.5 1.25 2\n"
        "TransformMatrix = 0 1 0 -1 0 0 0 0 1\nOffset = 1 -2 3.5\nElementType = MET_USHORT\n";
    write_bytes(dir.file("t.mha"), mha_head + "ElementDataFile = LOCAL\n" + raw(v));
    back = io::read_volume(dir.file("t.mha"));
    check_pattern(back);
    QVERIFY(near(back.direction, turned));
    write_bytes(dir.file("shear.mha"),
                "ObjectType = Image\nNDims = 3\nDimSize = 5 4 3\nTransformMatrix = 1 0 0 0.5 1 0 0 0 1\n"
                "ElementType = MET_USHORT\nElementDataFile = LOCAL\n" +
                    raw(v));
    expect_refused(dir.file("shear.mha"), "TransformMatrix: the directions of axes 0 and 1 are not orthogonal");
    // ITK's identity as written: axis-aligned.
    write_bytes(dir.file("id.mha"),
                "ObjectType = Image\nNDims = 3\nDimSize = 5 4 3\n"
                "TransformMatrix = 1 0 0 0 1 0 0 0 1\nElementType = MET_USHORT\n"
                "ElementDataFile = LOCAL\n" +
                    raw(v));
    QVERIFY(io::read_volume(dir.file("id.mha")).axis_aligned());
  }

  void nrrd_raw_gzip_detached_directions() {
    test::TempDir dir;
    const Volume v = pattern(VoxelType::F32);
    const std::string head =
        "NRRD0004\n# a comment\ntype: float\ndimension: 3\nsizes: 5 4 3\n"
        "space directions: (0.5,0,0) (0,1.25,0) (0,0,2)\nspace origin: (1,-2,3.5)\nendian: little\n";
    write_bytes(dir.file("a.nrrd"), head + "encoding: raw\n\n" + raw(v));
    Volume back = io::read_volume(dir.file("a.nrrd"));
    check_pattern(back);
    QCOMPARE(back.spacing, v.spacing);
    QCOMPARE(back.origin, v.origin);
    write_bytes(dir.file("b.nrrd"), head + "encoding: gzip\n\n" + gzip(raw(v)));
    check_pattern(io::read_volume(dir.file("b.nrrd")));
    write_bytes(dir.file("c.raw"), raw(v));
    write_bytes(dir.file("c.nhdr"), head + "encoding: raw\ndata file: c.raw\n\n");
    check_pattern(io::read_volume(dir.file("c.nhdr")));
    std::string text;
    for (std::size_t i = 0; i < v.voxel_count(); ++i) text += std::to_string(static_cast<int>(v.at(i))) + " ";
    write_bytes(dir.file("d.nrrd"), head + "encoding: ascii\n\n" + text);
    check_pattern(io::read_volume(dir.file("d.nrrd")));
  }

  void folder_of_slices_in_natural_order() {
    if (io::image_extensions().empty()) QSKIP("the image plugin is not built");
    test::TempDir dir;
    const std::string folder = dir.file("slices");
    std::filesystem::create_directories(folder);
    // slice_2 before slice_10; rows from the top, so j = height - 1 - row.
    const std::vector<std::string> names{"slice_1.png", "slice_2.png", "slice_10.png"};
    for (std::size_t z = 0; z < names.size(); ++z) {
      std::vector<std::uint8_t> px(5 * 4);
      for (int row = 0; row < 4; ++row)
        for (int x = 0; x < 5; ++x)
          px[static_cast<std::size_t>(row * 5 + x)] = static_cast<std::uint8_t>(100 * z + 10 * (3 - row) + x);
      io::write_image(folder + "/" + names[z], 5, 4, 1, px);
    }
    const Volume v = io::read_volume(folder, {std::array<double, 3>{0.5, 1.25, 2.0}, {}});
    QCOMPARE(v.type, VoxelType::U8);
    check_pattern(v);
    QCOMPARE(v.spacing, (std::array<double, 3>{0.5, 1.25, 2.0}));
    io::write_image(folder + "/slice_11.png", 3, 3, 1, std::vector<std::uint8_t>(9, 0));
    expect_refused(folder, "slice 3 (slice_11.png) is 3 x 3 pixels");
  }

  // A multi-page TIFF: a page per slice, the first z = 0; one page is a 2D image, not a volume.
  void multi_page_tiff() {
    if (io::image_extensions().empty()) QSKIP("the image plugin is not built");
    test::TempDir dir;
    std::vector<image::Image> pages;
    for (int z = 0; z < 3; ++z) {
      image::Image page;
      page.width = 5;
      page.height = 4;
      page.rgba8.resize(5 * 4 * 4);
      for (int row = 0; row < 4; ++row)
        for (int x = 0; x < 5; ++x) {
          std::uint8_t* q = &page.rgba8[static_cast<std::size_t>(4 * (row * 5 + x))];
          q[0] = q[1] = q[2] = static_cast<std::uint8_t>(100 * z + 10 * (3 - row) + x);
          q[3] = 255;
        }
      pages.push_back(page);
    }
    const std::string stack = dir.file("stack.tif");
    io::write_animation(stack, pages, 1);
    QCOMPARE(io::image_page_count(stack), 3);
    QVERIFY(io::is_volume_path(stack));
    QCOMPARE(io::volume_format(stack), std::string("multi-page TIFF"));
    const Volume v = io::read_volume(stack, {std::array<double, 3>{0.5, 1.25, 2.0}, {}});
    QCOMPARE(v.type, VoxelType::U8);
    check_pattern(v);
    const std::string single = dir.file("single.tif");
    io::write_image(single, 5, 4, 1, std::vector<std::uint8_t>(20, 7));
    QVERIFY(!io::is_volume_path(single));
    expect_refused(single, "a TIFF of one page is a 2D image");
  }

  void shared_ct_volumes() {
    AMESH_REQUIRE_SHARED_DATA();
    const std::string liver = test::shared_file("volumes/liver.inr.gz");
    const Volume v = io::read_volume(liver);
    QCOMPARE(v.dims, (std::array<std::int64_t, 3>{438, 353, 165}));
    QCOMPARE(v.type, VoxelType::U8);
    QVERIFY(std::abs(v.spacing[0] - 0.617) < 1e-3 && std::abs(v.spacing[2] - 1.333) < 1e-3);
    const volume::VolumeSummary s = volume::summarize(v);
    std::map<std::int64_t, std::size_t> labels;
    for (const auto& l : s.labels) labels[l.label] = l.voxels;
    QCOMPARE(labels.size(), std::size_t{5});
    QCOMPARE(labels[255], std::size_t{3160496});
    QCOMPARE(labels[127], std::size_t{314086});
    QCOMPARE(labels[85], std::size_t{17702});
    QCOMPARE(labels[84], std::size_t{2});
    const Volume skull = io::read_volume(test::shared_file("volumes/skull_2.9.inr"));
    QCOMPARE(skull.dims, (std::array<std::int64_t, 3>{64, 64, 64}));
    QCOMPARE(skull.type, VoxelType::F32);
  }

  void malformed_files_are_refused_clearly() {
    test::TempDir dir;
    auto inr = [](const std::string& keys) {
      std::string h = "#INRIMAGE-4#{\n" + keys;
      h += std::string(256 - h.size() % 256 - 4, '\n') + "##}\n";
      return h;
    };
    write_bytes(dir.file("short.inr"),
                inr("XDIM=10\nYDIM=10\nZDIM=10\nTYPE=unsigned fixed\nPIXSIZE=8 bits\n") + std::string(500, 'x'));
    expect_refused(dir.file("short.inr"), "truncated: the header declares 10 x 10 x 10 voxels of uint8 (1000 bytes)");
    // A header that claims a billion voxels with a few bytes of data: refused before allocating.
    write_bytes(dir.file("huge.inr"), inr("XDIM=1000\nYDIM=1000\nZDIM=1000\n") + "abc");
    expect_refused(dir.file("huge.inr"), "truncated");
    write_bytes(dir.file("huge.inr.gz"), gzip(inr("XDIM=1000\nYDIM=1000\nZDIM=1000\n") + "abc"));
    expect_refused(dir.file("huge.inr.gz"), "truncated");
    write_bytes(dir.file("absurd.inr"), inr("XDIM=100000\nYDIM=100000\nZDIM=100000\n"));
    expect_refused(dir.file("absurd.inr"), "larger than");
    write_bytes(dir.file("zero.inr"), inr("XDIM=0\nYDIM=10\nZDIM=10\n"));
    expect_refused(dir.file("zero.inr"), "not all positive");
    write_bytes(dir.file("vector.inr"), inr("XDIM=2\nYDIM=2\nZDIM=2\nVDIM=3\n"));
    expect_refused(dir.file("vector.inr"), "vector images are not supported");
    write_bytes(dir.file("type.inr"), inr("XDIM=2\nYDIM=2\nZDIM=2\nTYPE=complex\n"));
    expect_refused(dir.file("type.inr"), "TYPE=complex");
    write_bytes(dir.file("nomagic.inr"), std::string(300, 'a') + "##}");
    expect_refused(dir.file("nomagic.inr"), "not an INRIMAGE-4 file");
    write_bytes(dir.file("noend.inr"), "#INRIMAGE-4#{\nXDIM=2\n");
    expect_refused(dir.file("noend.inr"), "header is truncated");
    write_bytes(dir.file("spacing.inr"), inr("XDIM=2\nYDIM=2\nZDIM=2\nVX=-1\n") + std::string(8, '\0'));
    expect_refused(dir.file("spacing.inr"), "spacing");
    write_bytes(dir.file("damaged.inr.gz"),
                gzip(inr("XDIM=2\nYDIM=2\nZDIM=2\n") + std::string(8, '\0')).substr(0, 40) + std::string(30, 'z'));
    expect_refused(dir.file("damaged.inr.gz"), "");
    // NIfTI.
    const Volume v = pattern(VoxelType::U16);
    std::string n = nifti(v, 512);
    write_bytes(dir.file("cut.nii"), n.substr(0, 200));
    expect_refused(dir.file("cut.nii"), "header is truncated");
    write_bytes(dir.file("data.nii"), n.substr(0, n.size() - 10));
    expect_refused(dir.file("data.nii"), "truncated");
    std::string bad = n;
    put<std::int16_t>(bad, 70, 128);
    write_bytes(dir.file("rgb.nii"), bad);
    expect_refused(dir.file("rgb.nii"), "datatype 128");
    bad = n;
    put<float>(bad, 108, 12.0f);
    write_bytes(dir.file("offset.nii"), bad);
    expect_refused(dir.file("offset.nii"), "vox_offset");
    bad = n;
    std::memcpy(bad.data() + 344, "ni1", 4);
    write_bytes(dir.file("pair.nii"), bad);
    expect_refused(dir.file("pair.nii"), ".hdr + .img");
    bad = n;
    put<std::int32_t>(bad, 0, 12);
    write_bytes(dir.file("size.nii"), bad);
    expect_refused(dir.file("size.nii"), "sizeof_hdr");
    // MetaImage and NRRD.
    write_bytes(dir.file("a.mha"), "NDims = 3\nDimSize = 5 4\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n");
    expect_refused(dir.file("a.mha"), "DimSize = 5 4: 3 sizes expected");
    write_bytes(dir.file("b.mha"), "NDims = 3\nDimSize = 5 4 3\nElementType = MET_LONG\nElementDataFile = LOCAL\n");
    expect_refused(dir.file("b.mha"), "ElementType = MET_LONG");
    write_bytes(dir.file("c.mha"), "NDims = 3\nDimSize = 5 4 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\nabc");
    expect_refused(dir.file("c.mha"), "truncated");
    write_bytes(dir.file("d.mha"),
                "NDims = 3\nDimSize = 5 4 3\nElementType = MET_UCHAR\nCompressedData = True\nElementDataFile = "
                "LOCAL\nnot zlib at all");
    expect_refused(dir.file("d.mha"), "compressed voxel data is damaged");
    write_bytes(dir.file("a.nrrd"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 3\nencoding: bzip2\n\n");
    expect_refused(dir.file("a.nrrd"), "encoding: bzip2");
    write_bytes(dir.file("b.nrrd"), "PNG\n");
    expect_refused(dir.file("b.nrrd"), "not a NRRD file");
    write_bytes(dir.file("c.nrrd"), "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 5 4 -3\nencoding: raw\n\n");
    expect_refused(dir.file("c.nrrd"), "not positive whole numbers");
    // Numbers too large for an integer are refused before they are converted (fuzz finding).
    write_bytes(dir.file("e.mha"),
                "NDims = 22222222222222222222\nDimSize = 4 3 2\nElementType = MET_SHORT\nElementDataFile = LOCAL\n");
    expect_refused(dir.file("e.mha"), "NDims = 22222222222222222222: a whole number");
    write_bytes(dir.file("f.mha"),
                "NDims = 3\nDimSize = 2 2 2\nHeaderSize = 1e300\nElementType = MET_UCHAR\n"
                "ElementDataFile = f.raw\n");
    write_bytes(dir.file("f.raw"), "12345678");
    expect_refused(dir.file("f.mha"), "HeaderSize = 1e300");
    write_bytes(dir.file("d.nrrd"), "NRRD0004\ntype: uchar\ndimension: 2\nsizes: 5 1e40\nencoding: raw\n\n");
    expect_refused(dir.file("d.nrrd"), "not positive whole numbers");
    write_bytes(dir.file("e.nrrd"),
                "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nbyte skip: 1e99\nencoding: raw\n\n");
    expect_refused(dir.file("e.nrrd"), "byte skip = 1e99");
    write_bytes(dir.file("x.vol"), "x");
    expect_refused(dir.file("x.vol"), "not a 3D image by its name");
  }

  void cli_info_on_a_volume() {
    AMESH_REQUIRE_SHARED_DATA();
    const QString liver = QString::fromStdString(test::shared_file("volumes/liver.inr.gz"));
    QProcess p;
    p.start(AMESH_BINARY, {"info", liver});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 0);
    const QString text = p.readAllStandardOutput();
    QVERIFY2(text.contains("438 x 353 x 165 voxels of uint8") && text.contains("255: 3,160,496 voxels"),
             qPrintable(text));
    p.start(AMESH_BINARY, {"info", liver, "--json"});
    QVERIFY(p.waitForFinished(60000));
    const QJsonObject j = QJsonDocument::fromJson(p.readAllStandardOutput()).object();
    QCOMPARE(j["kind"].toString(), QString("volume"));
    QCOMPARE(j["labels"].toArray().size(), 5);
    QCOMPARE(j["labels"].toArray()[2].toObject()["voxels"].toInteger(), 17702);
    // Bad input: exit 2 with the file named.
    test::TempDir dir;
    write_bytes(dir.file("bad.nii"), "short");
    p.start(AMESH_BINARY, {"info", QString::fromStdString(dir.file("bad.nii"))});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 2);
    QVERIFY(QString(p.readAllStandardError()).contains("bad.nii"));
    p.start(AMESH_BINARY, {"info", liver, "--spacing", "1,2"});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 1);
  }
};

QTEST_GUILESS_MAIN(TestVolumeIo)
#include "test_volume_io.moc"
