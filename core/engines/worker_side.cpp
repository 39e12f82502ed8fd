// The worker's side: receives jobs on its channel (a memory file each), runs the engine under the
// job's memory budget and writes each reply (worker_protocol.h) back on the channel; stays for the
// next job after a result, ends after an error reply, when the caller closes the channel or goes,
// and after a few minutes without a job.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <memory>
#include <thread>

#include "core/engines/worker_process.h"
#include "core/engines/worker_protocol.h"

namespace amesh::engines {
using namespace protocol;

namespace {

bool g_in_worker = false;
bool g_peak_known = true;  // (whether this job's peak of resident memory could be started afresh)

// Caps the address space of this (child) process at its current size plus `budget`, and at
// three quarters of the machine's memory on top of what it has.
void limit_memory(std::size_t budget) {
#if defined(__SANITIZE_ADDRESS__)
  budget = 0;  // AddressSanitizer maps its shadow memory lazily: an address-space limit breaks it
#endif
  rlimit r{};
  if (::getrlimit(RLIMIT_AS, &r) != 0) return;
  // (Only the soft limit: the next job of this worker may need a higher one, or none.)
  if (budget == 0) {
    r.rlim_cur = r.rlim_max;
    ::setrlimit(RLIMIT_AS, &r);
    return;
  }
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
  r.rlim_cur = std::min<rlim_t>(r.rlim_max, static_cast<rlim_t>(current + budget));
  ::setrlimit(RLIMIT_AS, &r);
}

}  // namespace

bool in_worker() { return g_in_worker; }
void set_in_worker() { g_in_worker = true; }

namespace {

// The whole of the job file `fd` (read from its start: the caller's copy shares the offset).
std::string read_job(int fd) {
  struct stat st {};
  if (::fstat(fd, &st) != 0 || st.st_size < 0) return {};
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t at = 0;
  while (at < bytes.size()) {
    const ssize_t r = ::pread(fd, bytes.data() + at, bytes.size() - at, static_cast<off_t>(at));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    at += static_cast<std::size_t>(r);
  }
  bytes.resize(at);
  return bytes;
}

// The next job's file from the channel, -1 when the caller closed it or sent none within
// `idle_ms`.
int receive_job(int channel, int idle_ms) {
  pollfd p{channel, POLLIN, 0};
  int ready;
  while ((ready = ::poll(&p, 1, idle_ms)) < 0 && errno == EINTR) {
  }
  if (ready <= 0) return -1;
  char byte = 0;
  iovec io{&byte, 1};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int))];
  msghdr message{};
  message.msg_iov = &io;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof control;
  ssize_t r;
  while ((r = ::recvmsg(channel, &message, MSG_CMSG_CLOEXEC)) < 0 && errno == EINTR) {
  }
  if (r <= 0) return -1;
  for (cmsghdr* c = CMSG_FIRSTHDR(&message); c; c = CMSG_NXTHDR(&message, c))
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_RIGHTS) {
      int fd = -1;
      std::memcpy(&fd, CMSG_DATA(c), sizeof fd);
      return fd;
    }
  return -1;
}

// Starts this job's peak of resident memory afresh (a worker serves many jobs); false when the
// system does not allow it.
bool reset_peak_resident() {
  FILE* f = std::fopen("/proc/self/clear_refs", "w");
  if (!f) return false;
  const bool written = std::fputs("5", f) >= 0;
  return std::fclose(f) == 0 && written;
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
  result.report.worker_peak_bytes = g_peak_known ? peak_resident_bytes() : 0;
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

int worker_main(int channel) {
  // A crash is the caller's to report: no handler of a library may turn it into something else.
  for (int s : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(s, SIG_DFL);
  if (::getppid() == 1) return 1;  // (the caller has already gone)
  // Replies keep the channel to themselves: TetGen prints to standard output even when quiet
  // ("Found two facets intersect each other."), which goes to standard error instead.
  if (channel != STDOUT_FILENO) ::dup2(STDERR_FILENO, STDOUT_FILENO);
  // The worker ends with its caller (killed, or ended by a signal during a job): the caller's end
  // of the channel closes then. (Not PR_SET_PDEATHSIG: it fires when the thread that started the
  // worker ends, and a kept worker serves other threads' jobs.) It is in a process group of its
  // own, which the terminal's Ctrl+C does not reach.
  std::thread([channel] {
    pollfd p{channel, POLLRDHUP, 0};
    while (true) {
      const int ready = ::poll(&p, 1, -1);
      if (ready > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR))) ::_exit(0);
      if (ready < 0 && errno != EINTR) ::_exit(0);
    }
  }).detach();
  set_in_worker();
  constexpr int kIdleMs = 300 * 1000;
  while (true) {
    const int job_file = receive_job(channel, kIdleMs);
    if (job_file < 0) return 0;
    const std::string job = read_job(job_file);
    ::close(job_file);
    // (Without the reset the peak would be this worker's over all its jobs: "unknown" instead.)
    g_peak_known = reset_peak_resident();
    Reply reply = answer(job);
    std::string head(1, reply.status);
    if (reply.status != 'R') head += static_cast<char>('0' + static_cast<int>(reply.remedy));
    const std::uint64_t length = head.size() + reply.message.size();
    write_all(channel, reinterpret_cast<const char*>(&length), sizeof length);
    write_all(channel, head.data(), head.size());
    write_all(channel, reply.message.data(), reply.message.size());
    // After a failure the heap is not trusted with another job (an engine may have thrown out of
    // the middle of its work).
    if (reply.status != 'R') return 0;
    // (The heap stays as the job left it: giving it back would cost the next job as much again in
    // page faults, a third of a small Gmsh job. The caller keeps no worker whose job grew large.)
  }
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
