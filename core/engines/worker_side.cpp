// The worker's side: reads a job from its standard input, runs the engine under the job's memory
// budget and writes the reply (worker_protocol.h) to its standard output.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <memory>

#include "core/engines/worker_process.h"
#include "core/engines/worker_protocol.h"

namespace amesh::engines {
using namespace protocol;

namespace {

bool g_in_worker = false;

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

bool in_worker() { return g_in_worker; }
void set_in_worker() { g_in_worker = true; }

namespace {

// Everything on `fd` until its end.
std::string read_all(int fd) {
  std::string bytes;
  char buffer[1 << 16];
  while (true) {
    const ssize_t r = ::read(fd, buffer, sizeof buffer);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    bytes.append(buffer, static_cast<std::size_t>(r));
  }
  return bytes;
}

// This process's peak resident memory (VmHWM), 0 when unknown.
std::size_t peak_resident_bytes() {
  std::size_t kb = 0;
  if (FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    while (std::fgets(line, sizeof line, f))
      if (std::sscanf(line, "VmHWM: %zu kB", &kb) == 1) break;
    std::fclose(f);
  }
  return kb * 1024;
}

// The reply to send: 'R' and the result, or an error's kind letter, its remedy and its message.
struct Reply {
  char status = 'R';
  Remedy remedy = Remedy::None;
  std::string message;
};

// Runs the job: the request read, the memory limit set, the engine's mesh or refinement.
void run_job(const std::string& job, Reply& reply, std::size_t& budget, std::string& engine_name) {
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
  } else if (operation == Operation::Volume) {
    const volume::Volume image = get_volume(r);
    result = engine->mesh_volume(image, request, nullptr);
  } else {
    result = engine->mesh(request, nullptr);
  }
  result.report.worker_peak_bytes = peak_resident_bytes();
  Writer w;
  put_result(w, result);
  reply.message = w.take();
}

// The job's reply, every failure turned into an error reply of its kind.
Reply answer(const std::string& job) {
  Reply reply;
  std::size_t budget = 0;
  std::string engine_name = "engine";
  auto fail = [&reply](char status, Remedy remedy, std::string message) {
    reply.status = status;
    reply.remedy = remedy;
    reply.message = std::move(message);
  };
  try {
    run_job(job, reply, budget, engine_name);
  } catch (const std::bad_alloc&) {
    fail('E', budget ? Remedy::RaiseCellBudget : Remedy::None,
         budget ? over_budget_message(engine_name, budget) : engine_name + ": out of memory");
  } catch (const InvalidArgumentError& e) {
    fail('I', e.remedy(), e.what());
  } catch (const InvalidMeshError& e) {
    fail('M', e.remedy(), e.what());
  } catch (const FileError& e) {
    fail('F', e.remedy(), e.what());
  } catch (const std::exception& e) {
    const auto* known = dynamic_cast<const Error*>(&e);
    fail('E', known ? known->remedy() : Remedy::None, e.what());
  } catch (...) {
    fail('E', budget ? Remedy::RaiseCellBudget : Remedy::None,
         budget ? engine_name + ": the engine failed; it may have passed its memory budget (" +
                      std::to_string(budget >> 20) + " MiB for the cell budget)"
                : engine_name + ": unknown failure");
  }
  return reply;
}

}  // namespace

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
  const Reply reply = answer(read_all(in));
  write_all(out, &reply.status, 1);
  if (reply.status != 'R') {
    const char digit = static_cast<char>('0' + static_cast<int>(reply.remedy));
    write_all(out, &digit, 1);
  }
  write_all(out, reply.message.data(), reply.message.size());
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

}  // namespace amesh::engines
