// VTK XML unstructured grids (.vtu) through VTK's own reader and writer. VTK reports problems
// through its output window, whose messages are collected here and turned into a ParseError; before VTK
// sees the file, the declared point and cell counts are checked against the file size so that an
// absurd header never reaches VTK's allocator.
#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <charconv>
#include <cctype>
#include <fstream>
#include <cstdlib>
#include <algorithm>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include "core/errors.h"
#include "core/io/formats.h"
#include "core/io/output_file.h"
#include "core/io/vtk_grid.h"

namespace amesh::io {
namespace {

// While VTK reads or writes for us, its global output window is replaced by one that collects
// the messages (errors of the reader and of the pipeline alike), so that they become the text of
// our exception instead of being printed.
class CollectingWindow : public vtkOutputWindow {
 public:
  static CollectingWindow* New();
  vtkTypeMacro(CollectingWindow, vtkOutputWindow) void DisplayText(const char* text) override {
    if (!text || messages.size() > 2000) return;
    // VTK formats "ERROR: In file.cxx, line N\nvtkClass (0x...): message\n\n": keep the messages.
    std::string t(text);
    std::size_t start = 0;
    while (start < t.size()) {
      std::size_t end = t.find('\n', start);
      if (end == std::string::npos) end = t.size();
      const std::string line = t.substr(start, end - start);
      const auto colon = line.find("): ");
      const bool pipeline_echo = line.find("returned failure for request") != std::string::npos;
      if (colon != std::string::npos && !pipeline_echo && line.rfind("ERROR", 0) != 0 &&
          line.rfind("Warning", 0) != 0) {
        if (!messages.empty()) messages += "; ";
        messages += line.substr(colon + 3);
      }
      start = end + 1;
    }
  }
  std::string messages;
};
vtkStandardNewMacro(CollectingWindow);

// The output window and the logger's verbosity are global: one .vtu read or write at a time in the
// process (the Python module lets threads read files at once).
std::mutex& vtk_io_mutex() {
  static std::mutex m;
  return m;
}

class CollectVtkMessages {
 public:
  CollectVtkMessages()
      : lock_(vtk_io_mutex()),
        previous_(vtkOutputWindow::GetInstance()),
        display_(vtkObject::GetGlobalWarningDisplay()) {
    previous_->Register(nullptr);
    window_ = vtkSmartPointer<CollectingWindow>::New();
    vtkOutputWindow::SetInstance(window_);
    vtkObject::GlobalWarningDisplayOn();
    // VTK 9 also logs errors to stderr through vtkLogger.
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  }
  ~CollectVtkMessages() {
    vtkOutputWindow::SetInstance(previous_);
    previous_->UnRegister(nullptr);
    vtkObject::SetGlobalWarningDisplay(display_);
    vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_WARNING);
  }
  CollectVtkMessages(const CollectVtkMessages&) = delete;
  CollectVtkMessages& operator=(const CollectVtkMessages&) = delete;
  const std::string& messages() const { return window_->messages; }

 private:
  std::lock_guard<std::mutex> lock_;
  vtkOutputWindow* previous_;
  int display_;
  vtkSmartPointer<CollectingWindow> window_;
};

void check_declared_counts(const std::string& path, const std::string& head, std::size_t file_size) {
  // Compressed data can expand ~1000x; anything beyond that cannot be in the file.
  const double limit = 2000.0 * static_cast<double>(file_size) + 1000.0;
  static const std::regex counts(R"rx((NumberOfPoints|NumberOfCells)\s*=\s*"([^"]*)")rx");
  for (auto it = std::sregex_iterator(head.begin(), head.end(), counts); it != std::sregex_iterator(); ++it) {
    const std::string value = (*it)[2];
    long long n = 0;
    const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
    const auto line = 1 + std::count(head.begin(), head.begin() + it->position(), '\n');
    if (ec != std::errc() || end != value.data() + value.size() || n < 0) {
      throw ParseError(path, line, -1, std::string((*it)[1]) + "=\"" + value.substr(0, 30) + "\" is not a valid count");
    }
    if (static_cast<double>(n) > limit) {
      throw ParseError(path, line, -1,
                       "the header claims " + value + " " + ((*it)[1] == "NumberOfPoints" ? "points" : "cells") +
                           ", which cannot fit in a file of " + std::to_string(file_size) + " bytes");
    }
  }
}

// zlib expands at most about 1032:1, LZ4 255:1; LZMA more: a generous bound on what a block of
// compressed bytes can hold.
constexpr std::uint64_t kMaxCompressionRatio = 20000;

bool decode_base64(const char* text, std::size_t chars, std::string& out) {
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::uint32_t acc = 0;
  int bits = 0;
  for (std::size_t i = 0; i < chars; ++i) {
    const std::size_t v = alphabet.find(text[i]);
    if (v == std::string::npos) return false;
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xff));
    }
  }
  return true;
}

// Whether a compressed array's block sizes (blocks, block size, last block size) are what `remaining`
// bytes can decompress to. No blocks means no data: a last block of some size then is a
// contradiction VTK does not survive (fuzz_vtu: a segfault in vtkXMLDataParser::ReadBlock).
bool block_sizes_fit(std::uint64_t blocks, std::uint64_t block_size, std::uint64_t last, std::uint64_t remaining) {
  const std::uint64_t can_hold = remaining * kMaxCompressionRatio;
  return blocks == 0
             ? last == 0
             : block_size <= can_hold && last <= block_size && (block_size == 0 || blocks - 1 <= can_hold / block_size);
}

// The same for compressed arrays written inline (format="binary": base64 text inside each
// DataArray element, the block header encoded on its own first): VTK reserves what the header
// claims before it decodes anything (fuzz_vtu: seconds and gigabytes for a few kilobytes).
void check_inline_compressed_headers(const std::string& path, const std::string& head, std::size_t file_size) {
  if (head.find("format=\"binary\"") == std::string::npos) return;
  std::string text;
  if (file_size <= head.size()) {
    text = head;
  } else {
    // (Inline compressed arrays are base64 text in the XML: beyond 256 MB the check is left to VTK
    // rather than holding a second copy of the file.)
    if (file_size > (std::size_t{256} << 20)) return;
    std::ifstream in(path, std::ios::binary);
    text.resize(file_size);
    in.read(text.data(), static_cast<std::streamsize>(file_size));
    text.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  }
  const bool wide = text.find("header_type=\"UInt64\"") != std::string::npos;
  const bool big = text.find("byte_order=\"BigEndian\"") != std::string::npos;
  const std::size_t word = wide ? 8 : 4;
  int index = 0;
  for (std::size_t at = text.find("<DataArray"); at != std::string::npos;
       at = text.find("<DataArray", at + 1), ++index) {
    const std::size_t tag_end = text.find('>', at);
    if (tag_end == std::string::npos) return;
    const std::string tag = text.substr(at, tag_end - at);
    if (tag.find("format=\"binary\"") == std::string::npos || tag.back() == '/') continue;
    const std::size_t close = text.find("</DataArray", tag_end);
    const std::size_t end = close == std::string::npos ? text.size() : close;
    std::size_t start = tag_end + 1;
    while (start < end && std::isspace(static_cast<unsigned char>(text[start]))) ++start;
    const std::size_t chars = (3 * word + 2) / 3 * 4;
    std::string header;
    if (start + chars > end || !decode_base64(text.data() + start, chars, header) || header.size() < 3 * word) {
      throw ParseError(path, 0, -1, "the compressed inline array " + std::to_string(index) + " has no complete header");
    }
    auto read_word = [&](std::size_t i) {
      std::uint64_t v = 0;
      for (std::size_t k = 0; k < word; ++k)
        v = (v << 8) | static_cast<unsigned char>(header[i * word + (big ? k : word - 1 - k)]);
      return v;
    };
    const std::uint64_t blocks = read_word(0), block_size = read_word(1), last = read_word(2);
    const std::uint64_t remaining = end - start;  // base64 characters: 4 for every 3 bytes
    const bool table_fits = blocks <= remaining && (3 + blocks) * word * 4 <= remaining * 3 + 12;
    const bool sizes_fit = block_sizes_fit(blocks, block_size, last, remaining);
    if (blocks == 0 && last != 0) {
      throw ParseError(path, 0, -1,
                       "the compressed inline array " + std::to_string(index) +
                           " claims no blocks but a last block of " + std::to_string(last) + " bytes");
    }
    if (!table_fits || !sizes_fit) {
      throw ParseError(path, 0, -1,
                       "the compressed inline array " + std::to_string(index) + " claims " + std::to_string(blocks) +
                           " blocks of " + std::to_string(block_size) + " bytes, more than its " +
                           std::to_string(remaining) + " characters of data can hold");
    }
  }
}

// The AppendedData tag of `head` (empty when there is none), where it ends, and its encoding
// (raw or base64, checked), with the underscore before the data checked.
struct AppendedTag {
  std::size_t start = std::string::npos;  // "<AppendedData" in head
  std::size_t end = std::string::npos;    // its '>'
  bool raw = true;
};

AppendedTag appended_tag(const std::string& path, const std::string& head) {
  AppendedTag t;
  t.start = head.find("<AppendedData");
  t.end = t.start == std::string::npos ? std::string::npos : head.find('>', t.start);
  if (t.end == std::string::npos) return t;
  const std::string tag = head.substr(t.start, t.end - t.start);
  // The encoding attribute, in either quotes, spaces allowed around '='; none means raw (VTK).
  std::string encoding = "raw";
  static const std::regex attribute(R"(\sencoding\s*=\s*(["'])([^"']*)\1)");
  std::smatch m;
  if (std::regex_search(tag, m, attribute)) encoding = m[2].str();
  t.raw = encoding == "raw";
  // VTK reads any other encoding as raw bytes, and base64 text read as raw headers claims absurd
  // sizes (fuzz_vtu: 36 s and gigabytes for a 2 KB file with encoding="base80").
  if (!t.raw && encoding != "base64")
    throw ParseError(path, 0, -1, "the AppendedData encoding is '" + encoding + "'; VTK XML files use raw or base64");
  // The data begins after an underscore; without it VTK reads from wherever it stops looking
  // (fuzz_vtu: 25 s and gigabytes of allocations for a 2 KB file).
  std::size_t first = t.end + 1;
  while (first < head.size() && std::isspace(static_cast<unsigned char>(head[first]))) ++first;
  if (first < head.size() && head[first] != '_')
    throw ParseError(path, 0, -1, "the AppendedData section does not begin with '_', the mark before its data");
  return t;
}

// Every offset attribute before `stop` as VTK's XML parser sees it: spaces around '=' and inside
// the value are allowed, the number is read as a stream reads it (fuzz_vtu: `offset =" 625"`
// escaped a plain search, and VTK then spent seconds on the block table that array claimed). (A
// value opened by one quote may hold the other: `offset="25'"` is 25 to VTK.)
std::vector<std::size_t> appended_offsets(const std::string& path, const std::string& head, std::size_t stop) {
  static const std::regex offset_attribute(R"re(\soffset\s*=\s*(?:"([^"]*)"|'([^']*)'))re");
  std::vector<std::size_t> out;
  const auto head_stop = head.begin() + static_cast<std::ptrdiff_t>(stop);
  for (auto it = std::sregex_iterator(head.begin(), head_stop, offset_attribute); it != std::sregex_iterator(); ++it) {
    const std::string written = (*it)[1].matched ? (*it)[1].str() : (*it)[2].str();
    std::istringstream value(written);
    long long parsed = -1;
    value >> parsed;
    if (!value && !value.eof()) parsed = -1;
    if (parsed < 0)
      throw ParseError(path, 0, -1, "the appended offset \"" + written.substr(0, 30) + "\" is not a number of bytes");
    out.push_back(static_cast<std::size_t>(parsed));
  }
  return out;
}

// One compressed array's block header (blocks, block size, last block size) against the
// `remaining` bytes of the file after its start.
void check_block_header(const std::string& path, std::size_t offset, std::uint64_t blocks, std::uint64_t block_size,
                        std::uint64_t last, std::uint64_t remaining, std::size_t word, bool raw) {
  const bool table_fits = blocks <= remaining && (3 + blocks) * word <= remaining * (raw ? 1 : 2);
  const bool sizes_fit = block_sizes_fit(blocks, block_size, last, remaining);
  if (blocks == 0 && last != 0) {
    throw ParseError(path, 0, -1,
                     "the compressed array at appended offset " + std::to_string(offset) +
                         " claims no blocks but a last block of " + std::to_string(last) + " bytes");
  }
  if (!table_fits || !sizes_fit) {
    throw ParseError(path, 0, -1,
                     "the compressed array at appended offset " + std::to_string(offset) + " claims " +
                         std::to_string(blocks) + " blocks of " + std::to_string(block_size) +
                         " bytes, more than the " + std::to_string(remaining) + " bytes that follow can hold");
  }
}

// The block headers of compressed arrays in raw appended data: VTK allocates a table of as many
// entries as the first header word claims before it reads anything (a 3 KB file claiming two
// billion blocks took 8.6 GB; found by fuzz_vtu). Each claimed table must fit in the bytes that
// follow.
void check_compressed_headers(const std::string& path, const std::string& head, std::size_t file_size) {
  // The XML part (attributes and offsets) lies in `head`, the file's first bytes; the block
  // headers are read where the offsets point, a few bytes each.
  const AppendedTag tag = appended_tag(path, head);
  if (head.find("compressor=") == std::string::npos) return;
  // Arrays written inline (format="binary") are checked wherever they are, appended data or not.
  if (head.find("format=\"binary\"") != std::string::npos) check_inline_compressed_headers(path, head, file_size);
  if (tag.end == std::string::npos) return;
  const std::size_t base = head.find('_', tag.end);
  if (base == std::string::npos) return;
  const bool wide = head.find("header_type=\"UInt64\"") < tag.start;
  const bool big = head.find("byte_order=\"BigEndian\"") < tag.start;
  const std::size_t word = wide ? 8 : 4;
  std::ifstream in(path, std::ios::binary);
  auto bytes_at = [&](std::size_t start, std::size_t n) {
    std::string out(n, '\0');
    in.seekg(static_cast<std::streamoff>(start));
    in.read(out.data(), static_cast<std::streamsize>(n));
    if (!in) out.clear();
    in.clear();
    return out;
  };
  for (const std::size_t offset : appended_offsets(path, head, tag.start)) {
    const std::size_t start = base + 1 + offset;
    std::string header;
    if (tag.raw) {
      if (start + 3 * word <= file_size) header = bytes_at(start, 3 * word);
    } else {
      const std::size_t chars = (3 * word + 2) / 3 * 4;
      const std::string text = start + chars <= file_size ? bytes_at(start, chars) : std::string();
      if (text.size() != chars || !decode_base64(text.data(), chars, header)) header.clear();
    }
    if (header.size() < 3 * word)
      throw ParseError(path, 0, -1,
                       "the compressed array at appended offset " + std::to_string(offset) + " has no complete header");
    auto read_word = [&](std::size_t i) {
      std::uint64_t v = 0;
      for (std::size_t k = 0; k < word; ++k)
        v = (v << 8) | static_cast<unsigned char>(header[i * word + (big ? k : word - 1 - k)]);
      return v;
    };
    check_block_header(path, offset, read_word(0), read_word(1), read_word(2), file_size - start, word, tag.raw);
  }
}

// VTK's XML reader builds and destroys its element tree recursively: nesting of a hundred thousand
// elements overflows the stack (issue 28). VTK's own files nest about six deep; refuse more than
// kMaxDepth. The scan stops at the appended data, whose raw bytes are not XML.
constexpr int kMaxDepth = 64;
// Tensors have 9 components; allow far more, not absurdly more.
constexpr long long kMaxComponents = 4096;

// NumberOfComponents in one opening tag's text (VTK reserves components x tuples before it reads a
// value: issue 28's 539-byte file declaring 2147483647 components grew to 16.8 GB).
void check_components(const std::string& path, const std::string& tag, std::int64_t line) {
  static const std::regex components(R"rx(NumberOfComponents\s*=\s*"([^"]*)")rx");
  std::smatch m;
  if (!std::regex_search(tag, m, components)) return;
  const std::string value = m[1];
  long long n = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
  if (ec != std::errc() || end != value.data() + value.size() || n < 1 || n > kMaxComponents)
    throw ParseError(path, line, -1,
                     "NumberOfComponents=\"" + value.substr(0, 30) + "\" is not a component count of 1 to " +
                         std::to_string(kMaxComponents));
}

// The DataArray names of the PointData or CellData section being read: VTK's reader crashes on
// two CellData arrays of one name (a 1.4 KB file, SIGSEGV in ReadArrayForCells), so a repeated
// name in one section is refused. `tag` is a complete opening tag's text.
class ArrayNames {
 public:
  void opened(const std::string& path, const std::string& tag, std::int64_t line) {
    const std::string element = tag.substr(0, tag.find_first_of(" \t\r\n/>"));
    if (element == "PointData" || element == "CellData" || element == "FieldData") {
      section_ = element;
      names_.clear();
      return;
    }
    if (element != "DataArray") {
      if (element == "Points" || element == "Cells" || element == "Piece") section_.clear();
      return;
    }
    if (section_.empty()) return;
    static const std::regex name(R"rx((?:^|\s)Name\s*=\s*"([^"]*)")rx");
    std::smatch m;
    if (!std::regex_search(tag, m, name)) return;
    if (!names_.insert(m[1]).second)
      throw ParseError(
          path, line, -1,
          "two DataArrays named \"" + std::string(m[1]).substr(0, 40) + "\" in one <" + section_ + "> section");
  }

 private:
  std::string section_;
  std::set<std::string> names_;
};

// One pass over the XML up to the appended data: the nesting depth (at most kMaxDepth), every
// opening tag's declared component count, wherever in the file it stands, and the array names of
// each data section (ArrayNames).
void check_nesting(const std::string& path, std::size_t file_size) {
  ArrayNames names;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path + ": cannot open file for reading");
  enum { kText, kTagStart, kClosingOrOther, kOpening } state = kText;
  int depth = 0;
  std::int64_t line = 1, tag_line = 1;
  char previous = 0;
  char quote = 0;   // the quote an attribute value is open in (a '>' there ends nothing)
  std::string tag;  // the opening tag's text (its first 16 KiB)
  std::vector<char> chunk(1 << 20);
  for (std::size_t done = 0; done < file_size;) {
    in.read(chunk.data(), static_cast<std::streamsize>(std::min(chunk.size(), file_size - done)));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got == 0) break;
    done += got;
    for (std::size_t i = 0; i < got; ++i) {
      const char c = chunk[i];
      if (c == '\n') ++line;
      switch (state) {
        case kText:
          if (c == '<') state = kTagStart;
          break;
        case kTagStart:
          if (c == '/') {
            --depth;
            state = kClosingOrOther;
          } else if (c == '?' || c == '!') {
            state = kClosingOrOther;
          } else {
            if (++depth > kMaxDepth)
              throw ParseError(path, line, -1, "XML elements nested more than " + std::to_string(kMaxDepth) + " deep");
            state = kOpening;
            tag.assign(1, c);
            tag_line = line;
            quote = 0;
          }
          break;
        case kOpening:
          if (quote) {
            if (c == quote) quote = 0;
          } else if (c == '"' || c == '\'') {
            quote = c;
          } else if (c == '>') {
            if (previous == '/') --depth;
            state = kText;
            check_components(path, tag, tag_line);
            names.opened(path, tag, tag_line);
            if (tag.rfind("AppendedData", 0) == 0) return;  // (raw bytes follow)
            break;
          }
          if (tag.size() < (1 << 14)) tag.push_back(c);
          break;
        case kClosingOrOther:
          if (c == '>') state = kText;
          break;
      }
      previous = c;
    }
  }
}

}  // namespace

Mesh read_vtu_with_vtk(const std::string& path) {
  std::string head;
  std::size_t size = 0;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(path + ": cannot open file for reading");
    in.seekg(0, std::ios::end);
    size = static_cast<std::size_t>(in.tellg());
    in.seekg(0);
    head.resize(std::min<std::size_t>(size, 1 << 16));
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
  }
  if (size == 0) throw ParseError(path, 0, -1, "the file is empty");
  if (head.find("<VTKFile") == std::string::npos)
    throw ParseError(path, 1, -1, "not a VTK XML file (no <VTKFile> element)");
  if (head.find("UnstructuredGrid") == std::string::npos)
    throw ParseError(path, 1, -1, "not an UnstructuredGrid VTK XML file");
  check_declared_counts(path, head, size);
  check_compressed_headers(path, head, size);
  check_nesting(path, size);

  const CollectVtkMessages vtk_messages;
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  reader->SetFileName(path.c_str());
  try {
    reader->Update();
  } catch (const std::bad_alloc&) {
    throw ParseError(path, 0, -1, "the file declares more data than can be allocated");
  }
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (!vtk_messages.messages().empty() || reader->GetErrorCode() != 0) {
    const std::string& text = vtk_messages.messages();
    // The XML parser names the line ("... at line 5, column 81 ..."): keep it as the error's line.
    std::int64_t line = 0;
    static const std::regex at_line(R"(at line (\d+))");
    std::smatch match;
    if (std::regex_search(text, match, at_line)) line = std::stoll(match[1]);
    throw ParseError(path, line, -1, text.empty() ? "VTK could not read the file" : "VTK: " + text);
  }
  if (!grid || (grid->GetNumberOfPoints() == 0 && grid->GetNumberOfCells() == 0)) {
    throw ParseError(path, 0, -1, "the grid is empty (or the file is truncated)");
  }
  return grid_to_mesh(grid, path);
}

void write_vtu_with_vtk(const Mesh& mesh, const std::string& path) {
  const CollectVtkMessages vtk_messages;
  auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
  // VTK encodes into memory; the bytes go to the file through the one checked writer (VTK's own
  // file output says only "cannot write" on a full disk).
  writer->WriteToOutputStringOn();
  auto grid = mesh_to_grid(mesh);
  writer->SetInputData(grid);
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1 || writer->GetErrorCode() != 0 || !vtk_messages.messages().empty()) {
    throw FileError(path + ": cannot encode the mesh" +
                    (vtk_messages.messages().empty() ? "" : " (" + vtk_messages.messages() + ")"));
  }
  write_checked(path, writer->GetOutputString());
}

}  // namespace amesh::io
