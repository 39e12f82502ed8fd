// Printing shared by the amesh commands: number formatting, histogram and class tables, JSON
// pieces, the --format/--to options.
#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "cli/args.h"
#include "cli/json.h"
#include "core/classify.h"
#include "core/evaluation.h"
#include "core/io/mesh_io.h"
#include "core/mesh.h"
#include "core/quality.h"

namespace amesh::cli {

std::string fixed(double x, int digits = 4);
std::string plural_cells(const Mesh& m);
void print_bar_row(std::ostream& out, const std::string& label, std::int64_t count, std::int64_t total,
                   std::int64_t peak);
void print_histogram(std::ostream& out, const Histogram& h, int digits);
void histogram_json(Json& j, const Histogram& h);
void classes_json(Json& j, const Classification& c);
void print_classes(std::ostream& out, const Classification& c);
std::string mesh_headline(const std::string& path, const Mesh& m);
// A line about the cells' orientation when it is not all positive (p = d), else empty: a
// consistently flipped mesh is scored as its mirror; a mixed one has inverted cells.
std::string orientation_note(const Mesh& m);
void describe_cell(std::ostream& out, const Mesh& m, std::size_t cell, const CellEvaluation& e);
// The format named by option `name` (UsageError for an unknown name), or none.
std::optional<io::MeshFormat> format_option(const Args& args, const char* name);

}  // namespace amesh::cli
