#include "core/engines/worker_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <algorithm>
#include <cstdio>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <sstream>
#include <string_view>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>

#include "core/progress.h"

extern char** environ;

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
    if (std::fscanf(f, "%lu", &pages) == 1)
      current = static_cast<std::size_t>(pages) * static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    std::fclose(f);
  }
  const long phys = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGESIZE);
  if (phys > 0 && page > 0)
    budget = std::min(budget, static_cast<std::size_t>(phys) * static_cast<std::size_t>(page) / 4 * 3);
  rlimit r{};
  r.rlim_cur = r.rlim_max = static_cast<rlim_t>(current + budget);
  ::setrlimit(RLIMIT_AS, &r);
}

}  // namespace

namespace {

bool g_in_worker = false;

std::string over_budget_message(const std::string& what, std::size_t memory_budget) {
  return what + ": the mesh passed its memory budget (" + std::to_string(memory_budget >> 20) +
         " MiB for the cell budget)";
}

// --- the job and the reply as bytes --------------------------------------------------------

class Writer {
 public:
  void u64(std::uint64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void str(const std::string& v) {
    u64(v.size());
    bytes_ += v;
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    u64(v.size());
    raw(v.data(), v.size() * sizeof(T));
  }
  void raw(const void* p, std::size_t n) {
    if (n > 0) bytes_.append(static_cast<const char*>(p), n);
  }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Reader {
 public:
  explicit Reader(const std::string& bytes, std::size_t start = 0) : bytes_(bytes), at_(start) {}
  bool at_end() const { return at_ == bytes_.size(); }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    raw(&v, sizeof v);
    return v;
  }
  double f64() {
    double v = 0;
    raw(&v, sizeof v);
    return v;
  }
  std::string str() {
    const std::uint64_t n = count(1);
    std::string v = bytes_.substr(at_, n);
    at_ += n;
    return v;
  }
  template <class T>
  std::vector<T> vec() {
    const std::uint64_t n = count(sizeof(T));
    std::vector<T> v(n);
    raw(v.data(), n * sizeof(T));
    return v;
  }
  void raw(void* p, std::size_t n) {
    if (n > bytes_.size() - at_) throw EngineError("worker: truncated message");
    if (n == 0) return;  // (v.data() of an empty vector may be null)
    std::memcpy(p, bytes_.data() + at_, n);
    at_ += n;
  }

 private:
  std::uint64_t count(std::size_t element) {
    const std::uint64_t n = u64();
    if (n > (bytes_.size() - at_) / element) throw EngineError("worker: malformed message");
    return n;
  }
  const std::string& bytes_;
  std::size_t at_;
};

void put_attributes(Writer& w, const std::vector<Attribute>& list) {
  w.u64(list.size());
  for (const Attribute& a : list) {
    w.str(a.name);
    w.u64(static_cast<std::uint64_t>(a.components));
    w.vec(a.values);
  }
}

void put_mesh(Writer& w, const Mesh& m) {
  w.u64(static_cast<std::uint64_t>(m.dimension));
  w.u64(static_cast<std::uint64_t>(m.cell_dimension));
  w.vec(m.points);
  w.vec(m.cells);
  w.vec(m.regions);
  put_attributes(w, m.cell_attributes);
  put_attributes(w, m.vertex_attributes);
}

Mesh get_mesh(Reader& r) {
  Mesh m;
  m.dimension = static_cast<int>(r.u64());
  m.cell_dimension = static_cast<int>(r.u64());
  m.points = r.vec<double>();
  m.cells = r.vec<Index>();
  m.regions = r.vec<Index>();
  for (auto* list : {&m.cell_attributes, &m.vertex_attributes}) {
    const std::uint64_t n = r.u64();
    if (n > 1000) throw EngineError("worker: malformed message");
    for (std::uint64_t i = 0; i < n; ++i) {
      Attribute a;
      a.name = r.str();
      a.components = static_cast<int>(r.u64());
      a.values = r.vec<double>();
      list->push_back(std::move(a));
    }
  }
  return m;
}

void put_request(Writer& w, const MeshRequest& q) {
  const Plc& p = q.input;
  w.u64(static_cast<std::uint64_t>(p.dimension));
  w.vec(p.points);
  w.vec(p.point_markers);
  w.vec(p.segments);
  w.vec(p.segment_markers);
  w.u64(p.facets.size());
  for (const PlcFacet& f : p.facets) {
    w.u64(f.polygons.size());
    for (const auto& polygon : f.polygons) w.vec(polygon);
    w.vec(f.holes);
    w.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(f.marker)));
  }
  w.vec(p.holes);
  w.vec(p.regions);  // trivially copyable: a point, an attribute, a size bound
  w.u64(static_cast<std::uint64_t>(q.triangulation));
  w.f64(q.min_angle);
  w.f64(q.radius_edge);
  w.f64(q.min_dihedral);
  w.f64(q.max_size);
  w.u64(q.max_cells);
  w.u64(q.split_boundary ? 1 : 0);
  w.vec(q.extra_points);
  w.u64(q.engine_options.size());
  for (const auto& [name, value] : q.engine_options) {
    w.str(name);
    w.f64(value);
  }
}

MeshRequest get_request(Reader& r) {
  MeshRequest q;
  Plc& p = q.input;
  p.dimension = static_cast<int>(r.u64());
  p.points = r.vec<double>();
  p.point_markers = r.vec<int>();
  p.segments = r.vec<Index>();
  p.segment_markers = r.vec<int>();
  const std::uint64_t facets = r.u64();
  for (std::uint64_t i = 0; i < facets; ++i) {
    PlcFacet f;
    const std::uint64_t polygons = r.u64();
    for (std::uint64_t k = 0; k < polygons; ++k) f.polygons.push_back(r.vec<Index>());
    f.holes = r.vec<double>();
    f.marker = static_cast<int>(static_cast<std::int64_t>(r.u64()));
    p.facets.push_back(std::move(f));
  }
  p.holes = r.vec<double>();
  p.regions = r.vec<PlcRegion>();
  q.triangulation = static_cast<Triangulation>(r.u64());
  q.min_angle = r.f64();
  q.radius_edge = r.f64();
  q.min_dihedral = r.f64();
  q.max_size = r.f64();
  q.max_cells = r.u64();
  q.split_boundary = r.u64() != 0;
  q.extra_points = r.vec<double>();
  const std::uint64_t options = r.u64();
  for (std::uint64_t i = 0; i < options; ++i) {
    std::string name = r.str();
    q.engine_options[name] = r.f64();
  }
  return q;
}

void put_result(Writer& w, const MeshResult& result) {
  const MeshReport& t = result.report;
  w.str(t.engine);
  w.str(t.options);
  w.u64(t.input_points);
  w.u64(t.vertices);
  w.u64(t.cells);
  w.u64(t.steiner_points);
  w.f64(t.seconds);
  w.u64(t.warnings.size());
  for (const std::string& warning : t.warnings) w.str(warning);
  put_mesh(w, result.mesh);
}

MeshResult get_result(Reader& r) {
  MeshResult result;
  MeshReport& t = result.report;
  t.engine = r.str();
  t.options = r.str();
  t.input_points = r.u64();
  t.vertices = r.u64();
  t.cells = r.u64();
  t.steiner_points = r.u64();
  t.seconds = r.f64();
  const std::uint64_t warnings = r.u64();
  for (std::uint64_t i = 0; i < warnings; ++i) t.warnings.push_back(r.str());
  result.mesh = get_mesh(r);
  return result;
}

constexpr char kJobMagic[] = "amesh-worker-job-2";  // (2: error replies carry a remedy digit)
enum class Operation : std::uint64_t { Mesh = 1, Refine = 2 };

// --- the caller's side ---------------------------------------------------------------------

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

bool in_worker() { return g_in_worker; }
void set_in_worker() { g_in_worker = true; }

MeshResult mesh_in_worker(const std::string& engine, const MeshRequest& request, const CancelFlag* cancel) {
  Writer w;
  w.str(kJobMagic);
  w.str(engine);
  w.u64(static_cast<std::uint64_t>(Operation::Mesh));
  w.u64(memory_budget_for(request));
  put_request(w, request);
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

int worker_main(int in, int out) {
  // A crash is the caller's to report: no handler of a library may turn it into something else.
  for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(s, SIG_DFL);
  // The worker ends with its caller (killed, or ended by a signal during the job): it is in a
  // process group of its own, which the terminal's Ctrl+C does not reach.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() == 1) return 1;  // (the caller has already gone)
  // The reply keeps the channel to itself: TetGen prints to standard output even when quiet
  // ("Found two facets intersect each other."), which goes to standard error instead.
  if (out == STDOUT_FILENO) {
    const int reply = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 3);
    if (reply >= 0 && ::dup2(STDERR_FILENO, STDOUT_FILENO) >= 0) out = reply;
  }
  set_in_worker();
  std::string job;
  {
    char buffer[1 << 16];
    while (true) {
      const ssize_t r = ::read(in, buffer, sizeof buffer);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) break;
      job.append(buffer, static_cast<std::size_t>(r));
    }
  }
  char status = 'R';
  Remedy remedy = Remedy::None;
  std::string message;
  std::size_t budget = 0;
  std::string engine_name = "engine";
  try {
    Reader r(job);
    if (r.str() != kJobMagic) throw EngineError("worker: not a job of this version of amesh");
    engine_name = r.str();
    const auto operation = static_cast<Operation>(r.u64());
    budget = r.u64();
    const MeshRequest request = get_request(r);
    limit_memory(budget);
    const std::unique_ptr<Mesher> engine = make_engine(engine_name);
    MeshResult result;
    if (operation == Operation::Refine) {
      const Mesh mesh = get_mesh(r);
      result = engine->refine_mesh(mesh, request, nullptr);
    } else {
      result = engine->mesh(request, nullptr);
    }
    Writer w;
    put_result(w, result);
    message = w.take();
  } catch (const std::bad_alloc&) {
    status = 'E';
    if (budget) remedy = Remedy::RaiseCellBudget;
    message = budget ? over_budget_message(engine_name, budget) : engine_name + ": out of memory";
  } catch (const InvalidArgumentError& e) {
    status = 'I';
    remedy = e.remedy();
    message = e.what();
  } catch (const InvalidMeshError& e) {
    status = 'M';
    remedy = e.remedy();
    message = e.what();
  } catch (const FileError& e) {
    status = 'F';
    remedy = e.remedy();
    message = e.what();
  } catch (const std::exception& e) {
    status = 'E';
    if (const auto* known = dynamic_cast<const Error*>(&e)) remedy = known->remedy();
    message = e.what();
  } catch (...) {
    status = 'E';
    if (budget) remedy = Remedy::RaiseCellBudget;
    message = budget ? engine_name + ": the engine failed; it may have passed its memory budget (" +
                           std::to_string(budget >> 20) + " MiB for the cell budget)"
                     : engine_name + ": unknown failure";
  }
  write_all(out, &status, 1);
  if (status != 'R') {
    const char digit = static_cast<char>('0' + static_cast<int>(remedy));
    write_all(out, &digit, 1);
  }
  write_all(out, message.data(), message.size());
  ::close(out);
  return 0;
}

std::string run_isolated(const std::function<std::string()>& work, const CancelFlag* cancel, const std::string& what,
                         std::size_t memory_budget) {
  check_cancel(cancel);
  try {
    return work();
  } catch (const std::bad_alloc&) {
    if (memory_budget) throw EngineError(over_budget_message(what, memory_budget), Remedy::RaiseCellBudget);
    throw EngineError(what + ": out of memory");
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw EngineError(e.what());
  } catch (...) {
    // TetGen reports running out of memory (and other failures) by throwing an int.
    if (memory_budget)
      throw EngineError(what + ": the engine failed; it may have passed its memory budget (" +
                            std::to_string(memory_budget >> 20) + " MiB for the cell budget)",
                        Remedy::RaiseCellBudget);
    throw EngineError(what + ": unknown failure");
  }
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
