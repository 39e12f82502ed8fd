// Engines that can neither be interrupted nor trusted not to crash or exit on bad input (TetGen,
// CGAL's Mesh_3, cgal2d's Lloyd steps, Netgen, Gmsh) run in a worker process: a started
// `amesh-worker` program (lib/amesh/amesh-worker next to the programs' folder), never a fork of the
// caller, whose other threads (Qt's, a thread pool's) may hold locks a forked child would wait on
// for ever. The whole engine call goes to the worker: the request is written to a memory file that
// is sent on the worker's channel (a socket), the result comes back on the channel; the caller
// polls the cancel flag every 50 ms and kills the worker when it is set. A worker that returned a
// result is kept for the next job of its engine (one per engine, each ends after five idle minutes
// or with the caller; not one whose job's peak memory passed 256 MB); after an error, a crash, a
// cancel or a time limit the next job gets a new one. A crash
// of the worker becomes an EngineError, never the end of the caller's process; errors keep their
// kind. (POSIX only.)
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/engines/mesher.h"

namespace amesh::engines {

// The worker could not be started or its reply not be read (not the engine's failure).
class WorkerError : public EngineError {
 public:
  using EngineError::EngineError;
};

// Whether this process is the worker (the engines then compute in place).
bool in_worker();
void set_in_worker();

// `engine`'s mesh(request) in a worker process; the result as engine->mesh would return it. A
// worker that gave a result is kept for the next job unless `keep_worker` is false (a library call
// that leaves memory no call frees).
MeshResult mesh_in_worker(const std::string& engine, const MeshRequest& request, const CancelFlag* cancel,
                          bool keep_worker = true);
// `engine`'s refine_mesh(mesh, request) in a worker process.
MeshResult refine_in_worker(const std::string& engine, const Mesh& mesh, const MeshRequest& request,
                            const CancelFlag* cancel);

// `engine`'s mesh_volume(image, request) in a worker process.
MeshResult volume_in_worker(const std::string& engine, const volume::Volume& image, const MeshRequest& request,
                            const CancelFlag* cancel);

// The process ids of the workers kept between jobs, of `engine` or all (for tests and diagnostics).
std::vector<int> kept_workers(const std::string& engine = {});

// Waits for the kept workers that have ended (a kept worker leaves after five idle minutes) so
// that none stays a zombie; every use of the pool does it too. For a long-lived program that may
// run no engine for a while (the studio calls it every minute).
void reap_kept_workers();

// The worker's side: receives jobs (as mesh_in_worker sends them) on `channel`, runs each and
// writes its reply back, until the channel closes, a job fails or none comes for five minutes.
// The program amesh-worker is this call.
int worker_main(int channel);

// Inside the worker, the part of an engine call that may crash or run out of memory: runs `work`
// and returns its bytes; failures become EngineErrors with the engine's name (`what`), running
// out of memory under `memory_budget` says so. (Outside the worker, an engine delegates the whole
// call with mesh_in_worker first; this is then only reached by a direct call, and runs in place.)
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
