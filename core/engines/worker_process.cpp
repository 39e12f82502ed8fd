// The caller's side of the worker process: starts amesh-worker with a job (worker_protocol.h),
// reads its reply within the time limit, the cancel flag and a size bound, and turns how it ended
// into a result or an error.
#include "core/engines/worker_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string_view>

#include "core/engines/worker_protocol.h"
#include "core/progress.h"

extern char** environ;

namespace amesh::engines {

std::size_t memory_budget_for(const MeshRequest& request) {
  if (request.max_cells == 0) return 0;
  return std::max<std::size_t>(std::size_t{1} << 30, request.max_cells * 1024);
}

using namespace protocol;

namespace {

namespace fs = std::filesystem;

// The worker program: $AMESH_WORKER when set; else ../lib/amesh/amesh-worker next to the running
// program (the build tree and an installation), the build tree and the installation prefix this
// was configured with.
std::string worker_program() {
  if (const char* env = std::getenv("AMESH_WORKER"); env && *env) return env;
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "lib" / "amesh" / "amesh-worker");
#ifdef AMESH_WORKER_BUILD_PATH
  candidates.emplace_back(AMESH_WORKER_BUILD_PATH);
#endif
#ifdef AMESH_WORKER_INSTALL_PATH
  candidates.emplace_back(AMESH_WORKER_INSTALL_PATH);
#endif
  for (const fs::path& c : candidates)
    if (::access(c.c_str(), X_OK) == 0) return c.string();
  std::string tried;
  for (const fs::path& c : candidates) tried += " " + c.string();
  throw WorkerError("the engine worker program amesh-worker was not found (looked for:" + tried + ")");
}

// A memory file holding `bytes` (the worker's standard input), or for its standard error.
int memory_file(const std::string& engine, const char* name, const std::string& bytes = {}) {
  const int fd = ::memfd_create(name, MFD_CLOEXEC);
  if (fd < 0) throw WorkerError(engine + ": cannot create the worker's " + name + ": " + std::strerror(errno));
  write_all(fd, bytes.data(), bytes.size());
  ::lseek(fd, 0, SEEK_SET);
  return fd;
}

// The last line the worker printed to its standard error (an engine's own words, e.g. TetGen's
// "Found two facets intersect each other." or an assertion), printable characters only.
std::string last_words(int fd) {
  const off_t size = ::lseek(fd, 0, SEEK_END);
  if (size <= 0) return {};
  const off_t from = std::max<off_t>(0, size - 2048);
  std::string text(static_cast<std::size_t>(size - from), '\0');
  const ssize_t r = ::pread(fd, text.data(), text.size(), from);
  text.resize(r > 0 ? static_cast<std::size_t>(r) : 0);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ')) text.pop_back();
  if (const auto nl = text.find_last_of('\n'); nl != std::string::npos) text.erase(0, nl + 1);
  std::string clean;
  for (const char c : text)
    if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) clean += c;
  return clean.size() > 200 ? clean.substr(0, 200) + "..." : clean;
}

#if defined(__SANITIZE_ADDRESS__)
void forward_error_output(int fd) {
  char buffer[4096];
  off_t at = 0;
  for (ssize_t r; (r = ::pread(fd, buffer, sizeof buffer, at)) > 0; at += r) write_all(STDERR_FILENO, buffer, r);
}
#endif

// On every way out (also an exception, e.g. no memory for the reply): the worker is killed
// unless it has ended, the pipe closed and the worker waited for.
struct Reaper {
  pid_t pid;
  int fd;
  bool done = false;
  int status = 0;
  void finish(bool kill_first) {
    if (done) return;
    done = true;
    // (The whole process group: a worker's own children, e.g. of a wrapper script, go with it.)
    if (kill_first) {
      ::kill(-pid, SIGKILL);
      ::kill(pid, SIGKILL);
    }
    ::close(fd);
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    ::kill(-pid, SIGKILL);  // (what the worker left running)
  }
  ~Reaper() { finish(true); }
};

// Starts the worker for `engine` with standard input `input`, output `output` and error `error`.
pid_t spawn_worker(const std::string& engine, int input, int output, int error) {
  const std::string program = worker_program();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, input, 0);
  posix_spawn_file_actions_adddup2(&actions, output, 1);
  posix_spawn_file_actions_adddup2(&actions, error, 2);
  char* argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(engine.c_str()),
                  nullptr};  // (the engine for ps)
  // In a process group of its own, so that stopping it stops whatever it started.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, program.c_str(), &actions, &attributes, argv, environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw WorkerError(engine + ": cannot start the worker " + program + ": " + std::strerror(spawned));
  return pid;
}

// How reading the reply ended.
enum class Ending { Complete, Cancelled, TimeUp, Broken, TooLong };

// Reads the worker's reply until it closes its output; polls the cancel flag and the time limit
// every 50 ms.
Ending read_reply(int fd, const CancelFlag* cancel, double time_limit, std::size_t limit, std::string& received,
                  int& broken_errno) {
  const auto start = std::chrono::steady_clock::now();
  char buffer[1 << 16];
  while (true) {
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 50);
    if (cancel && cancel->load()) return Ending::Cancelled;
    if (time_limit > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > time_limit)
      return Ending::TimeUp;
    if (ready < 0) {
      if (errno == EINTR) continue;
      broken_errno = errno;
      return Ending::Broken;
    }
    if (ready == 0) continue;
    const ssize_t r = ::read(fd, buffer, sizeof buffer);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) {
      broken_errno = errno;
      return Ending::Broken;
    }
    if (r == 0) return Ending::Complete;  // end of data: the worker closed its output or died
    received.append(buffer, static_cast<std::size_t>(r));
    if (received.size() > limit) return Ending::TooLong;
  }
}

// A worker that ended by a signal: a crash of the engine (on its input), or stopped from outside.
[[noreturn]] void throw_signalled(const std::string& engine, int signal, const std::string& said) {
  const std::string what = "signal " + std::to_string(signal) + ": " + strsignal(signal);
  const std::string words = said.empty() ? std::string() : " (it said: \"" + said + "\")";
  if (signal == SIGKILL || signal == SIGTERM || signal == SIGINT || signal == SIGHUP || signal == SIGQUIT)
    throw WorkerError(engine + ": the engine's worker was stopped from outside (" + what +
                      "): by another program or by the system, e.g. when memory ran out" + words);
  throw EngineError(engine + " crashed (" + what + ")" + words +
                    "; this happens on invalid input such as self-intersecting facets");
}

// The first `n` bytes in hex ("52 0a ff ..."), for a reply that is not one.
std::string hex_excerpt(const std::string& bytes, std::size_t n) {
  static const char digits[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < std::min(n, bytes.size()); ++i) {
    const auto b = static_cast<unsigned char>(bytes[i]);
    if (i) out += ' ';
    out += digits[b >> 4];
    out += digits[b & 15];
  }
  return out + (bytes.size() > n ? " ..." : "");
}

// The worker's reply: a result, or an error of its kind with its remedy (one digit) and message.
MeshResult decode_reply(const std::string& engine, const std::string& received) {
  if (received[0] == 'R') {
    Reader r(received, 1);
    MeshResult result = get_result(r);
    if (!r.at_end()) throw EngineError(engine + ": malformed reply from the worker (trailing bytes)");
    validate(result.mesh, engine + " result");
    return result;
  }
  if (received.size() < 2) throw EngineError(engine + ": truncated reply from the worker (no error message)");
  const int digit = received[1] - '0';
  const auto remedy =
      digit >= 0 && digit <= static_cast<int>(Remedy::TetrahedraliseB) ? static_cast<Remedy>(digit) : Remedy::None;
  // (An error message is a line of text: anything else is not a reply of the worker.)
  const bool kind_known = std::string_view("IMFE").find(received[0]) != std::string_view::npos;
  if (!kind_known || digit < 0 || digit > 9 || received.size() > 64 * 1024)
    throw WorkerError(engine + ": the worker's reply is not valid (" + std::to_string(received.size()) +
                      " bytes starting with " + hex_excerpt(received, 12) + ")");
  const std::string payload = received.substr(2);
  switch (received[0]) {
    case 'I':
      throw InvalidArgumentError(payload, remedy);
    case 'M':
      throw InvalidMeshError(payload, remedy);
    case 'F':
      throw FileError(payload, remedy);
    default:
      throw EngineError(payload, remedy);
  }
}

// The largest reply a result within the request's cell budget can be: its cells and as many
// vertices (at most 4 corners and 3 coordinates each), with room for the report; 16 GiB without a
// budget.
std::size_t reply_limit_for(const MeshRequest& request) {
  if (request.max_cells == 0) return std::size_t{16} << 30;
  const double bytes =
      static_cast<double>(request.max_cells) * (4 * sizeof(Index) + 3 * sizeof(double) + sizeof(Index));
  return static_cast<std::size_t>(std::min(bytes, 16.0 * (1ull << 30))) + (std::size_t{64} << 20);
}

MeshResult run_job(const std::string& engine, const std::string& job, const CancelFlag* cancel, double time_limit,
                   std::size_t reply_limit) {
  check_cancel(cancel);
  // The job in a memory file: the worker's standard input (no pipe to fill, nothing to block on);
  // its standard error in another, read when it has ended.
  const int input = memory_file(engine, "input", job);
  int error = -1;
  try {
    error = memory_file(engine, "standard error");
  } catch (...) {
    ::close(input);
    throw;
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } close_error{error};
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    ::close(input);
    throw WorkerError(engine + ": cannot create a pipe: " + std::strerror(errno));
  }
  pid_t pid = 0;
  try {
    pid = spawn_worker(engine, input, fds[1], error);
  } catch (...) {
    ::close(input);
    ::close(fds[0]);
    ::close(fds[1]);
    throw;
  }
  ::close(input);
  ::close(fds[1]);
  Reaper reaper{pid, fds[0]};
  std::string received;
  int broken_errno = 0;
  const Ending ending = read_reply(fds[0], cancel, time_limit, reply_limit, received, broken_errno);
  reaper.finish(ending != Ending::Complete);
#if defined(__SANITIZE_ADDRESS__)
  forward_error_output(error);  // (a sanitizer's report in the worker stays visible)
#endif
  const int status = reaper.status;
  if (ending == Ending::Cancelled) throw Cancelled();
  if (ending == Ending::TimeUp) {
    std::ostringstream limit;
    limit << time_limit;
    throw TimeLimitError(engine + ": stopped at the time limit (" + limit.str() + " s)");
  }
  if (ending == Ending::Broken)
    throw WorkerError(engine + ": the worker's reply could not be read: " + std::strerror(broken_errno));
  if (ending == Ending::TooLong)
    throw WorkerError(engine + ": the worker's reply passed " + std::to_string(reply_limit >> 20) +
                      " MiB, more than a mesh within the cell budget: not a valid reply (the worker was stopped)");
  if (WIFSIGNALED(status)) throw_signalled(engine, WTERMSIG(status), last_words(error));
  if (received.empty()) {
    const std::string said = last_words(error);
    throw EngineError(engine + " ended without a result (exit status " +
                      std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")" +
                      (said.empty() ? std::string() : ": \"" + said + "\""));
  }
  return decode_reply(engine, received);
}

}  // namespace

MeshResult mesh_in_worker(const std::string& engine, const MeshRequest& request, const CancelFlag* cancel) {
  Writer w;
  w.str(kJobMagic);
  w.str(engine);
  w.u64(static_cast<std::uint64_t>(Operation::Mesh));
  w.u64(memory_budget_for(request));
  put_request(w, request);
  return run_job(engine, w.take(), cancel, request.time_limit, reply_limit_for(request));
}

MeshResult volume_in_worker(const std::string& engine, const volume::Volume& image, const MeshRequest& request,
                            const CancelFlag* cancel) {
  Writer w;
  w.str(kJobMagic);
  w.str(engine);
  w.u64(static_cast<std::uint64_t>(Operation::Volume));
  w.u64(memory_budget_for(request) + image.bytes.size() * 4);
  put_request(w, request);
  put_volume(w, image);
  return run_job(engine, w.take(), cancel, request.time_limit, reply_limit_for(request));
}

MeshResult refine_in_worker(const std::string& engine, const Mesh& mesh, const MeshRequest& request,
                            const CancelFlag* cancel) {
  Writer w;
  w.str(kJobMagic);
  w.str(engine);
  w.u64(static_cast<std::uint64_t>(Operation::Refine));
  w.u64(memory_budget_for(request));
  put_request(w, request);
  put_mesh(w, mesh);
  return run_job(engine, w.take(), cancel, request.time_limit, reply_limit_for(request));
}

}  // namespace amesh::engines
