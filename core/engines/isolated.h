// Runs a computation in a forked child process, for engines that can neither be interrupted nor
// trusted not to crash or exit on bad input (TetGen). The child sends its result through a pipe;
// the parent polls the cancel flag every 50 ms and kills the child when it is set. A crash of
// the child becomes an EngineError, never the end of the caller's process. (POSIX only.)
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/engines/mesher.h"

namespace amesh::engines {

// `work` runs in the child and returns the bytes to send back; an EngineError it throws is sent
// back and rethrown here. `what` names the engine in messages.
// `memory_budget` (bytes, 0: none): the child's address space may grow by at most this much (and
// never beyond three quarters of the machine's memory); running out there is reported as the
// budget being exceeded, not as a crash.
std::string run_isolated(const std::function<std::string()>& work, const CancelFlag* cancel, const std::string& what,
                         std::size_t memory_budget = 0);
// The memory budget for a request's cell budget (about 1 KiB per cell, at least 1 GiB).
std::size_t memory_budget_for(const MeshRequest& request);

// A tetrahedral mesh (points, cells, regions) as bytes for the trip from the child, and back;
// unpack_mesh validates what it rebuilds.
std::string pack_mesh(const Mesh& mesh);
Mesh unpack_mesh(const std::string& bytes, const std::string& what);

// A worker's reply: lines of text (the engine's options, warnings, counts; no line holds a
// newline) followed by the mesh.
struct WorkerReply {
  std::vector<std::string> lines;
  Mesh mesh;
};
std::string pack_reply(const std::vector<std::string>& lines, const Mesh& mesh);
WorkerReply unpack_reply(const std::string& bytes, const std::string& what);

}  // namespace amesh::engines
