// The caller's side of the worker process: starts amesh-worker with a job (worker_protocol.h),
// reads its reply within the time limit, the cancel flag and a size bound, and turns how it ended
// into a result or an error.
#include "core/engines/worker_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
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

// A started worker: its process, the channel (jobs out, replies in) and the memory file its
// standard output and error go to.
struct Worker {
  pid_t pid = 0;
  int channel = -1;
  int error = -1;
  std::string program;
  std::string engine;   // (the only engine it runs)
  bool reused = false;  // (it has served a job before this one)
  int status = 0;       // (how it ended, once waited for)
};

// Stops `w` unless it has ended (the whole process group: a worker's own children, e.g. of a
// wrapper script, go with it), closes its channel and waits for it; `status` says how it ended.
// (Its standard error stays open until close_error, to be read.)
void retire(Worker& w, bool kill_first) {
  if (w.pid <= 0) return;
  if (kill_first) {
    ::kill(-w.pid, SIGKILL);
    ::kill(w.pid, SIGKILL);
  }
  ::close(w.channel);
  while (::waitpid(w.pid, &w.status, 0) < 0 && errno == EINTR) {
  }
  ::kill(-w.pid, SIGKILL);  // (what the worker left running)
  w.pid = 0;
}

void close_error(Worker& w) {
  if (w.error >= 0) ::close(w.error);
  w.error = -1;
}

// Workers between jobs, kept so that the next job need not start one and open the engine's
// libraries again (about 0.15 s); one for each engine it ran (one engine's library state never
// meets another's: an engine comparison keeps all seven) and the program it was started from, at
// most eight (the oldest goes first). A kept worker that ended meanwhile (it leaves after five
// idle minutes) is waited for and dropped at the pool's next look at any engine (or reap()), so
// that it does not stay a zombie until its own engine runs again.
class WorkerPool {
 public:
  static constexpr std::size_t kKept = 8;
  static WorkerPool& instance() {
    static auto* pool = new WorkerPool();  // (never destroyed: kept workers end when this process does)
    return *pool;
  }
  bool take(const std::string& program, const std::string& engine, Worker& out) {
    const std::lock_guard lock(mutex_);
    reap_locked();
    auto it = std::find_if(idle_.begin(), idle_.end(),
                           [&](const Worker& w) { return w.program == program && w.engine == engine; });
    if (it == idle_.end()) return false;
    out = std::move(*it);
    idle_.erase(it);
    out.reused = true;
    return true;
  }
  void reap() {
    const std::lock_guard lock(mutex_);
    reap_locked();
  }
  std::vector<int> pids(const std::string& engine) {
    const std::lock_guard lock(mutex_);
    reap_locked();
    std::vector<int> out;
    for (const Worker& w : idle_)
      if (engine.empty() || w.engine == engine) out.push_back(static_cast<int>(w.pid));
    return out;
  }
  void give(Worker w) {
    Worker dropped;
    {
      const std::lock_guard lock(mutex_);
      reap_locked();
      // One per engine (two jobs of one engine at once leave the older worker), the oldest first
      // beyond kKept.
      auto same = std::find_if(idle_.begin(), idle_.end(),
                               [&](const Worker& k) { return k.program == w.program && k.engine == w.engine; });
      if (same == idle_.end() && idle_.size() >= kKept) same = idle_.begin();
      if (same != idle_.end()) {
        dropped = std::move(*same);
        idle_.erase(same);
      }
      idle_.push_back(std::move(w));
    }
    retire(dropped, true);
    close_error(dropped);
  }

 private:
  // Kept workers that have ended: waited for (no zombie), their files closed, dropped.
  void reap_locked() {
    idle_.erase(std::remove_if(idle_.begin(), idle_.end(),
                               [](Worker& w) {
                                 if (::waitpid(w.pid, &w.status, WNOHANG) != w.pid) return false;
                                 ::close(w.channel);
                                 ::close(w.error);
                                 return true;
                               }),
                idle_.end());
  }

  std::mutex mutex_;
  std::vector<Worker> idle_;
};

// The caller's environment with glibc's transparent huge pages for the worker's heap
// (GLIBC_TUNABLES=glibc.malloc.hugetlb=1, added to what the variable says): an engine's memory
// is touched for the first time in every new worker, and with 4 KiB pages those faults were a
// sixth of TetGen's time for 1.27 M tetrahedra (5.07 s, 4.24 s with the tunable). A kernel
// without THP ignores it.
std::vector<std::string> worker_environment() {
  std::vector<std::string> out;
  bool tunables = false;
  for (char** e = environ; e && *e; ++e) {
    std::string entry = *e;
    if (entry.rfind("GLIBC_TUNABLES=", 0) == 0) {
      tunables = true;
      if (entry.find("glibc.malloc.hugetlb") == std::string::npos)
        entry += (entry.size() > 15 ? ":" : "") + std::string("glibc.malloc.hugetlb=1");
    }
    out.push_back(std::move(entry));
  }
  if (!tunables) out.emplace_back("GLIBC_TUNABLES=glibc.malloc.hugetlb=1");
  return out;
}

// Starts the worker `program` for `engine` on `channel` (its standard input and output), its
// standard error going to `error`.
pid_t spawn_worker(const std::string& engine, const std::string& program, int channel, int error) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  // (The channel is its standard output too; the worker sends that to its standard error.)
  posix_spawn_file_actions_adddup2(&actions, channel, 0);
  posix_spawn_file_actions_adddup2(&actions, channel, 1);
  posix_spawn_file_actions_adddup2(&actions, error, 2);
  char* argv[] = {const_cast<char*>(program.c_str()), nullptr};
  // In a process group of its own, so that stopping it stops whatever it started.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  std::vector<std::string> environment = worker_environment();
  std::vector<char*> envp;
  for (std::string& e : environment) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawn(&pid, program.c_str(), &actions, &attributes, argv, envp.data());
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw WorkerError(engine + ": cannot start the worker " + program + ": " + std::strerror(spawned));
  return pid;
}

// A new worker of `program`.
Worker start_worker(const std::string& engine, const std::string& program) {
  Worker w;
  w.program = program;
  w.engine = engine;
  w.error = memory_file(engine, "standard error");
  int ends[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, ends) != 0) {
    ::close(w.error);
    throw WorkerError(engine + ": cannot create the worker's channel: " + std::strerror(errno));
  }
  try {
    w.pid = spawn_worker(engine, program, ends[1], w.error);
  } catch (...) {
    ::close(ends[0]);
    ::close(ends[1]);
    ::close(w.error);
    throw;
  }
  ::close(ends[1]);
  w.channel = ends[0];
  return w;
}

// Sends the job file `job` to the worker (the file itself, not its bytes: nothing to block on);
// false when the worker is gone.
bool send_job(const Worker& w, int job) {
  char byte = 'J';
  iovec io{&byte, 1};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int))] = {};
  msghdr message{};
  message.msg_iov = &io;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof control;
  cmsghdr* c = CMSG_FIRSTHDR(&message);
  c->cmsg_level = SOL_SOCKET;
  c->cmsg_type = SCM_RIGHTS;
  c->cmsg_len = CMSG_LEN(sizeof(int));
  std::memcpy(CMSG_DATA(c), &job, sizeof job);
  ssize_t r;
  while ((r = ::sendmsg(w.channel, &message, MSG_NOSIGNAL)) < 0 && errno == EINTR) {
  }
  return r == 1;
}

// How reading the reply ended: all of it read, the worker's channel closed before, cancelled, at
// the time limit, a read error, or a reply declaring more than a result can be.
enum class Ending { Complete, Closed, Cancelled, TimeUp, Broken, TooLong };

// Reads the worker's reply (its length, then as many bytes); polls the cancel flag and the time
// limit every 50 ms.
Ending read_reply(int fd, const CancelFlag* cancel, double time_limit, std::size_t limit, std::string& received,
                  int& broken_errno) {
  const auto start = std::chrono::steady_clock::now();
  char buffer[1 << 16];
  std::uint64_t length = 0;
  bool have_length = false;
  std::string head;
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
    const std::size_t want =
        have_length ? std::min<std::uint64_t>(sizeof buffer, length - received.size()) : sizeof length - head.size();
    ssize_t r = ::read(fd, buffer, want);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0 && errno == ECONNRESET) r = 0;  // (it ended with the job unread)
    if (r < 0) {
      broken_errno = errno;
      return Ending::Broken;
    }
    if (r == 0) {  // the worker closed its channel or died
      if (!have_length) received = head;
      return Ending::Closed;
    }
    if (!have_length) {
      head.append(buffer, static_cast<std::size_t>(r));
      if (head.size() < sizeof length) continue;
      std::memcpy(&length, head.data(), sizeof length);
      have_length = true;
      if (length > limit) {
        received = head;
        return Ending::TooLong;
      }
      received.reserve(length);
    } else {
      received.append(buffer, static_cast<std::size_t>(r));
    }
    if (received.size() == length) return Ending::Complete;
  }
}

// Whether a worker's ending signal came from outside (another program, the system), not from a
// crash of the engine.
bool from_outside(int signal) {
  return signal == SIGKILL || signal == SIGTERM || signal == SIGINT || signal == SIGHUP || signal == SIGQUIT;
}

// A worker that ended by a signal: a crash of the engine (on its input), or stopped from outside.
[[noreturn]] void throw_signalled(const std::string& engine, int signal, const std::string& said) {
  const std::string what = "signal " + std::to_string(signal) + ": " + strsignal(signal);
  const std::string words = said.empty() ? std::string() : " (it said: \"" + said + "\")";
  if (from_outside(signal))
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
  if (!received.empty() && received[0] == 'R') {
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

// The largest peak of resident memory of a job whose worker is kept for the next.
constexpr std::size_t kKeptPeakBytes = std::size_t{256} << 20;

// The job on one worker: a kept one when there is one, else a new one. On success the worker is
// kept for the next job; on every other way out (also an exception, e.g. no memory for the
// reply) it is stopped and waited for. `stale` is set when a kept worker had ended before it
// could take the job or crashed on it (the job is then the caller's to send to a new one).
MeshResult run_on_worker(const std::string& engine, const std::string& program, int job, const CancelFlag* cancel,
                         double time_limit, std::size_t reply_limit, bool keep, bool& stale) {
  stale = false;
  Worker w;
  if (!WorkerPool::instance().take(program, engine, w)) w = start_worker(engine, program);
  struct Lease {
    Worker& w;
    ~Lease() {
      retire(w, true);
      close_error(w);
    }
  } lease{w};
  // (This job's standard error from the start: the last words below are its own. A new
  // worker's file is empty, and what it writes before it reads the job is this job's too.)
  if (w.reused && ::ftruncate(w.error, 0) == 0) ::lseek(w.error, 0, SEEK_SET);
  std::string received;
  int broken_errno = 0;
  const Ending ending = send_job(w, job)
                            ? read_reply(w.channel, cancel, time_limit, reply_limit, received, broken_errno)
                            : Ending::Closed;
  if (ending == Ending::Complete && !received.empty()) {
#if defined(__SANITIZE_ADDRESS__)
    forward_error_output(w.error);  // (a sanitizer's report in the worker stays visible)
#endif
    if (received[0] != 'R') return decode_reply(engine, received);  // (throws; the worker is stopped)
    MeshResult result = decode_reply(engine, received);
    // (A worker whose job grew large is not kept: its memory goes back to the system at once.)
    if (result.report.worker_peak_bytes > kKeptPeakBytes || !keep) return result;
    WorkerPool::instance().give(std::move(w));
    w.pid = 0;
    w.error = -1;
    return result;
  }
  retire(w, ending != Ending::Closed);
#if defined(__SANITIZE_ADDRESS__)
  forward_error_output(w.error);
#endif
  const int status = w.status;
  if (ending == Ending::Cancelled) throw Cancelled();
  if (ending == Ending::TimeUp) {
    std::ostringstream limit;
    limit << time_limit;
    throw TimeLimitError(engine + ": stopped at the time limit (" + limit.str() + " s)");
  }
  if (ending == Ending::Broken)
    throw WorkerError(engine + ": the worker's reply could not be read: " + std::strerror(broken_errno));
  if (ending == Ending::TooLong)
    throw WorkerError(engine + ": the worker's reply is not valid: it declares more than " +
                      std::to_string(reply_limit >> 20) +
                      " MiB, more than a mesh within the cell budget can be (the worker was stopped)");
  if (WIFSIGNALED(status)) {
    // A kept worker that crashed may have been brought down by what earlier jobs left in its
    // library (Gmsh's finalize and initialize again in one process): the job goes once more to a
    // new worker, whose crash is then the engine's verdict. (Seen once in CI: gmsh crashed with
    // SIGSEGV in test_engines' regions-and-holes case, whose gmsh jobs run on the worker earlier
    // cases kept; not in 20 runs since.)
    const int signal = WTERMSIG(status);
    if (w.reused && !from_outside(signal)) {
      stale = true;
      return {};
    }
    throw_signalled(engine, signal, last_words(w.error));
  }
  if (received.empty()) {
    if (w.reused && WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      stale = true;  // (a kept worker that left before it read the job: no fault of the job)
      return {};
    }
    const std::string said = last_words(w.error);
    throw EngineError(engine + " ended without a result (exit status " +
                      std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")" +
                      (said.empty() ? std::string() : ": \"" + said + "\""));
  }
  throw WorkerError(engine + ": the worker's reply is not valid (" + std::to_string(received.size()) +
                    " bytes, cut short, starting with " + hex_excerpt(received, 12) + ")");
}

MeshResult run_job(const std::string& engine, const std::string& job, const CancelFlag* cancel, double time_limit,
                   std::size_t reply_limit, bool keep = true) {
  check_cancel(cancel);
  const std::string program = worker_program();
  // The job in a memory file, which the worker receives on its channel.
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } input{memory_file(engine, "input", job)};
  bool stale = true;
  while (true) {
    MeshResult result = run_on_worker(engine, program, input.fd, cancel, time_limit, reply_limit, keep, stale);
    if (!stale) return result;
  }
}

}  // namespace

std::vector<int> kept_workers(const std::string& engine) { return WorkerPool::instance().pids(engine); }

void reap_kept_workers() { WorkerPool::instance().reap(); }

MeshResult mesh_in_worker(const std::string& engine, const MeshRequest& request, const CancelFlag* cancel,
                          bool keep_worker) {
  Writer w;
  w.str(kJobMagic);
  w.str(engine);
  w.u64(static_cast<std::uint64_t>(Operation::Mesh));
  w.u64(memory_budget_for(request));
  put_request(w, request);
  return run_job(engine, w.take(), cancel, request.time_limit, reply_limit_for(request), keep_worker);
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
