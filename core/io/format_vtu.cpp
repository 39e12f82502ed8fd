// VTK XML unstructured grids (.vtu) through VTK's own reader and writer. VTK reports problems
// through its error events, which are collected here and turned into a ParseError; before VTK
// sees the file, the declared point and cell counts are checked against the file size so that an
// absurd header never reaches VTK's allocator.
#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <charconv>
#include <fstream>
#include <algorithm>
#include <regex>

#include "core/errors.h"
#include "core/io/formats.h"
#include "core/io/vtk_grid.h"

namespace amesh::io {
namespace {

// Collects the messages of VTK error and warning events.
struct Messages {
  std::string text;
  static void on_event(vtkObject*, unsigned long, void* client, void* call) {
    auto* self = static_cast<Messages*>(client);
    const char* message = static_cast<const char*>(call);
    if (message && self->text.size() < 2000) {
      std::string m(message);
      // VTK prefixes messages with the source location of its own code: keep the last line.
      while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
      const auto cut = m.rfind('\n');
      if (cut != std::string::npos) m = m.substr(cut + 1);
      if (!self->text.empty()) self->text += "; ";
      self->text += m;
    }
  }
};

// VTK's pipeline also prints errors to its global output window; the messages we need arrive
// through the observers, so the global display is off while VTK reads or writes for us.
class QuietVtk {
 public:
  QuietVtk() : previous_(vtkObject::GetGlobalWarningDisplay()) { vtkObject::GlobalWarningDisplayOff(); }
  ~QuietVtk() { vtkObject::SetGlobalWarningDisplay(previous_); }
  QuietVtk(const QuietVtk&) = delete;
  QuietVtk& operator=(const QuietVtk&) = delete;

 private:
  int previous_;
};

vtkSmartPointer<vtkCallbackCommand> observer(Messages& messages) {
  auto cb = vtkSmartPointer<vtkCallbackCommand>::New();
  cb->SetCallback(&Messages::on_event);
  cb->SetClientData(&messages);
  return cb;
}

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
      throw ParseError(path, line, -1, "the header claims " + value + " " + ((*it)[1] == "NumberOfPoints" ? "points" : "cells") +
                                           ", which cannot fit in a file of " + std::to_string(file_size) + " bytes");
    }
  }
}

}  // namespace

Mesh read_vtu(const std::string& path) {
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
  if (head.find("<VTKFile") == std::string::npos) throw ParseError(path, 1, -1, "not a VTK XML file (no <VTKFile> element)");
  if (head.find("UnstructuredGrid") == std::string::npos) throw ParseError(path, 1, -1, "not an UnstructuredGrid VTK XML file");
  check_declared_counts(path, head, size);

  const QuietVtk quiet;
  Messages messages;
  auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
  const auto cb = observer(messages);
  reader->AddObserver(vtkCommand::ErrorEvent, cb);
  reader->AddObserver(vtkCommand::WarningEvent, cb);
  reader->SetFileName(path.c_str());
  try {
    reader->Update();
  } catch (const std::bad_alloc&) {
    throw ParseError(path, 0, -1, "the file declares more data than can be allocated");
  }
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (!messages.text.empty() || reader->GetErrorCode() != 0) {
    throw ParseError(path, 0, -1, messages.text.empty() ? "VTK could not read the file" : "VTK: " + messages.text);
  }
  if (!grid || (grid->GetNumberOfPoints() == 0 && grid->GetNumberOfCells() == 0)) {
    throw ParseError(path, 0, -1, "the grid is empty (or the file is truncated)");
  }
  return grid_to_mesh(grid, path);
}

void write_vtu(const Mesh& mesh, const std::string& path) {
  const QuietVtk quiet;
  Messages messages;
  auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
  const auto cb = observer(messages);
  writer->AddObserver(vtkCommand::ErrorEvent, cb);
  writer->SetFileName(path.c_str());
  auto grid = mesh_to_grid(mesh);
  writer->SetInputData(grid);
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1 || !messages.text.empty()) {
    throw FileError(path + ": cannot write the file" + (messages.text.empty() ? "" : " (" + messages.text + ")"));
  }
}

}  // namespace amesh::io
