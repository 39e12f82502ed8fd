// The progress line of amesh: on stderr when it is a terminal and --quiet was not given, one
// line "amesh: reading box.vtu  42 %" rewritten in place, cleared when the command ends.
#pragma once

#include "core/progress.h"

namespace amesh::cli {

// Enables the line (main does this once, from isatty(2) and --quiet).
void enable_progress_line(bool on);
// The Progress commands hand to long functions; null when the line is off.
Progress* progress_line();
// Clears the line (before the command's output or an error message).
void end_progress_line();

}  // namespace amesh::cli
