#include "core/engines/isolated.h"

#include <poll.h>
#include <signal.h>
#include <algorithm>
#include <cstdio>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>

namespace amesh::engines {
namespace {

void write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

}  // namespace

std::size_t memory_budget_for(const MeshRequest& request) {
  if (request.max_cells == 0) return 0;
  return std::max<std::size_t>(std::size_t{1} << 30, request.max_cells * 1024);
}

namespace {

// Caps the address space of this (child) process at its current size plus `budget`, and at
// three quarters of the machine's memory on top of what it has.
void limit_memory(std::size_t budget) {
#if defined(__SANITIZE_ADDRESS__)
  budget = 0;  // AddressSanitizer maps its shadow memory lazily: an address-space limit breaks it
#endif
  if (budget == 0) return;
  std::size_t current = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    unsigned long pages = 0;
    if (std::fscanf(f, "%lu", &pages) == 1) current = static_cast<std::size_t>(pages) * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    std::fclose(f);
  }
  const long phys = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (phys > 0 && page > 0) budget = std::min(budget, static_cast<std::size_t>(phys) * static_cast<std::size_t>(page) / 4 * 3);
  rlimit r{};
  r.rlim_cur = r.rlim_max = static_cast<rlim_t>(current + budget);
  ::setrlimit(RLIMIT_AS, &r);
}

}  // namespace

std::string run_isolated(const std::function<std::string()>& work, const CancelFlag* cancel, const std::string& what,
                         std::size_t memory_budget) {
  int fds[2];
  if (::pipe(fds) != 0) throw EngineError(what + ": cannot create a pipe: " + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw EngineError(what + ": cannot start a worker process: " + std::strerror(errno));
  }
  if (pid == 0) {
    // Child: compute, send 'R' + result or 'E' + message, and leave without running the
    // parent's exit handlers. Crash handlers the parent installed (a test framework's, the
    // application's) must not run here: a crash is reported by the parent.
    for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(s, SIG_DFL);
    ::close(fds[0]);
    limit_memory(memory_budget);
    std::string message;
    char status = 'R';
    const std::string over_budget = what + ": the mesh passed its memory budget (" + std::to_string(memory_budget >> 20) +
                                    " MiB for the cell budget); loosen the bounds or raise the budget (--max-cells)";
    try {
      message = work();
    } catch (const std::bad_alloc&) {
      status = 'E';
      message = memory_budget ? over_budget : what + ": out of memory";
    } catch (const std::exception& e) {
      status = 'E';
      message = e.what();
    } catch (...) {
      // TetGen reports running out of memory (and other failures) by throwing an int.
      status = 'E';
      message = memory_budget ? what + ": the engine failed; it may have passed its memory budget (" + std::to_string(memory_budget >> 20) +
                                    " MiB for the cell budget): loosen the bounds or raise the budget (--max-cells)"
                              : what + ": unknown failure";
    }
    write_all(fds[1], &status, 1);
    write_all(fds[1], message.data(), message.size());
    ::close(fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string received;
  char buffer[1 << 16];
  bool cancelled = false;
  while (true) {
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, 50);
    if (cancel && cancel->load()) {
      cancelled = true;
      ::kill(pid, SIGKILL);
      break;
    }
    if (ready < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (ready == 0) continue;
    const ssize_t r = ::read(fds[0], buffer, sizeof buffer);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;  // end of data: the child closed the pipe or died
    received.append(buffer, static_cast<std::size_t>(r));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (cancelled) throw Cancelled();
  if (WIFSIGNALED(status)) {
    throw EngineError(what + " crashed (signal " + std::to_string(WTERMSIG(status)) + ": " + strsignal(WTERMSIG(status)) +
                      "); this happens on invalid input such as self-intersecting facets");
  }
  if (received.empty()) {
    throw EngineError(what + " ended without a result (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  }
  if (received[0] == 'E') throw EngineError(received.substr(1));
  return received.substr(1);
}

std::string pack_mesh(const Mesh& mesh) {
  std::string bytes;
  auto put = [&bytes](const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); };
  const std::int64_t header[4] = {mesh.dimension, mesh.cell_dimension, static_cast<std::int64_t>(mesh.vertex_count()),
                                  static_cast<std::int64_t>(mesh.cell_count())};
  put(header, sizeof header);
  const char has_regions = mesh.has_regions() ? 1 : 0;
  put(&has_regions, 1);
  put(mesh.points.data(), mesh.points.size() * sizeof(double));
  put(mesh.cells.data(), mesh.cells.size() * sizeof(Index));
  if (has_regions) put(mesh.regions.data(), mesh.regions.size() * sizeof(Index));
  return bytes;
}

Mesh unpack_mesh(const std::string& bytes, const std::string& what) {
  std::int64_t header[4];
  if (bytes.size() < sizeof header + 1) throw EngineError(what + ": truncated result from the worker process");
  std::memcpy(header, bytes.data(), sizeof header);
  const bool has_regions = bytes[sizeof header] != 0;
  Mesh m;
  m.dimension = static_cast<int>(header[0]);
  m.cell_dimension = static_cast<int>(header[1]);
  const auto nv = static_cast<std::size_t>(header[2]);
  const auto nc = static_cast<std::size_t>(header[3]);
  const auto k = static_cast<std::size_t>(m.cell_dimension + 1);
  const std::size_t expected = sizeof header + 1 + nv * static_cast<std::size_t>(m.dimension) * sizeof(double) +
                               nc * k * sizeof(Index) + (has_regions ? nc * sizeof(Index) : 0);
  if (m.dimension < 2 || m.dimension > 3 || k < 1 || k > 4 || bytes.size() != expected) {
    throw EngineError(what + ": malformed result from the worker process");
  }
  const char* cursor = bytes.data() + sizeof header + 1;
  m.points.resize(nv * static_cast<std::size_t>(m.dimension));
  std::memcpy(m.points.data(), cursor, m.points.size() * sizeof(double));
  cursor += m.points.size() * sizeof(double);
  m.cells.resize(nc * k);
  std::memcpy(m.cells.data(), cursor, m.cells.size() * sizeof(Index));
  cursor += m.cells.size() * sizeof(Index);
  if (has_regions) {
    m.regions.resize(nc);
    std::memcpy(m.regions.data(), cursor, nc * sizeof(Index));
  }
  validate(m, what + " result");
  return m;
}

std::string pack_reply(const std::vector<std::string>& lines, const Mesh& mesh) {
  std::string bytes = std::to_string(lines.size()) + '\n';
  for (const std::string& line : lines) bytes += line.substr(0, line.find('\n')) + '\n';
  return bytes + pack_mesh(mesh);
}

WorkerReply unpack_reply(const std::string& bytes, const std::string& what) {
  std::size_t at = 0;
  auto line = [&] {
    const std::size_t eol = bytes.find('\n', at);
    if (eol == std::string::npos) throw EngineError(what + ": truncated reply from the worker process");
    std::string text = bytes.substr(at, eol - at);
    at = eol + 1;
    return text;
  };
  const std::string count = line();
  char* end = nullptr;
  const unsigned long n = std::strtoul(count.c_str(), &end, 10);
  if (count.empty() || *end != '\0') throw EngineError(what + ": malformed reply from the worker process");
  WorkerReply reply;
  for (unsigned long i = 0; i < n; ++i) reply.lines.push_back(line());
  reply.mesh = unpack_mesh(bytes.substr(at), what);
  return reply;
}

}  // namespace amesh::engines
