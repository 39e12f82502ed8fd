#include "core/io/output_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <optional>
#include <random>

#include "core/errors.h"
#include "core/io/text_reader.h"

namespace amesh::io {
namespace fs = std::filesystem;

namespace {

// The hidden folders of writes in progress, for the signal handler: fixed slots (no allocation),
// a path becomes visible to the handler only once it is complete.
constexpr int kSlots = 32;
struct Slot {
  std::atomic<bool> claimed{false};
  std::atomic<bool> ready{false};
  char path[4096];
};
Slot g_slots[kSlots];

int claim_slot(const std::string& folder) {
  if (folder.size() >= sizeof g_slots[0].path) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (!g_slots[i].claimed.compare_exchange_strong(expected, true)) continue;
    std::memcpy(g_slots[i].path, folder.c_str(), folder.size() + 1);
    g_slots[i].ready.store(true);
    return i;
  }
  return -1;  // (more than kSlots writes at once: the folder is still removed on every normal way out)
}

void release_slot(int i) {
  if (i < 0) return;
  g_slots[i].ready.store(false);
  g_slots[i].claimed.store(false);
}

// Removes the files in a folder with system calls only (safe in a signal handler).
void remove_files_raw(const char* path) {
  const int dir = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    alignas(8) char buffer[4096];
    for (long n; (n = ::syscall(SYS_getdents64, dir, buffer, sizeof buffer)) > 0;) {
      for (long at = 0; at < n;) {
        struct Entry {
          std::uint64_t inode;
          std::int64_t offset;
          unsigned short length;
          unsigned char type;
          char name[1];
        };
        const auto* e = reinterpret_cast<const Entry*>(buffer + at);
        const bool dots = e->name[0] == '.' && (e->name[1] == 0 || (e->name[1] == '.' && e->name[2] == 0));
        if (!dots) ::unlinkat(dir, e->name, 0);
        at += e->length;
      }
    }
    ::close(dir);
  }
}

// Removes a folder and the files in it with system calls only (safe in a signal handler). Another
// thread may still make a file in it while the handler runs, so the folder is emptied again until
// it goes.
void remove_folder_raw(const char* path) {
  for (int round = 0; round < 50; ++round) {
    remove_files_raw(path);
    if (::rmdir(path) == 0 || errno != ENOTEMPTY) return;
  }
}

void on_signal(int signal) {
  for (Slot& s : g_slots)
    if (s.ready.load()) remove_folder_raw(s.path);
  // SA_RESETHAND restored the default action and SA_NODEFER lets it through at once.
  ::raise(signal);
}

constexpr std::string_view kPrefix = ".amesh-write-";

// A hidden folder of a process that no longer runs (killed during a write): `.amesh-write-<pid>-X`.
bool is_leftover(const std::string& name) {
  if (name.rfind(kPrefix, 0) != 0) return false;
  const std::size_t dash = name.find('-', kPrefix.size());
  if (dash == std::string::npos || dash == kPrefix.size()) return false;
  long pid = 0;
  for (std::size_t i = kPrefix.size(); i < dash; ++i) {
    if (name[i] < '0' || name[i] > '9' || pid > 1'000'000'000) return false;
    pid = pid * 10 + (name[i] - '0');
  }
  return pid > 0 && pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

void remove_leftovers(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (is_leftover(name)) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
}

void sync_path(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// The hidden folder of one write: registered for the signal handler, removed on every way out.
class Staging {
 public:
  // The name is known to the signal handler before the folder exists, and the folder is removed
  // before the name is forgotten: a signal at any moment finds every folder of this write (with
  // mkdtemp, one between its mkdir and the registration was left behind).
  Staging(const std::string& path, const fs::path& dir) {
    static constexpr char kLetters[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
    std::random_device random;
    for (int attempt = 0;; ++attempt) {
      std::string suffix(6, 'a');
      for (char& c : suffix) c = kLetters[random() % (sizeof kLetters - 1)];
      folder_ = dir / (std::string(kPrefix) + std::to_string(::getpid()) + "-" + suffix);
      slot_ = claim_slot(folder_.string());
      if (::mkdir(folder_.c_str(), 0700) == 0) return;
      const int error = errno;
      release_slot(slot_);
      slot_ = -1;
      if (error != EEXIST || attempt >= 100)
        throw FileError(path + ": cannot write into " + dir.string() + ": " + write_failure(error));
    }
  }
  ~Staging() {
    std::error_code ec;
    fs::remove_all(folder_, ec);
    release_slot(slot_);
  }
  Staging(const Staging&) = delete;
  Staging& operator=(const Staging&) = delete;
  const fs::path& folder() const { return folder_; }

 private:
  fs::path folder_;
  int slot_ = -1;
};

// Files of the staging folder, the main target's name last: a reader that checks the pair (a .node
// beside an .ele) finds the new main file only beside its new companions.
std::vector<fs::path> staged_files(const fs::path& folder, const fs::path& main_name) {
  std::vector<fs::path> made, last;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    (entry.path().filename() == main_name ? last : made).push_back(entry.path());
  std::sort(made.begin(), made.end());
  made.insert(made.end(), last.begin(), last.end());
  return made;
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
    text.replace(at, from.size(), to);
  return text;
}

struct Identity {
  std::optional<std::pair<dev_t, ino_t>> file;
  std::string path;  // the real path (of the folder, with the name when the file does not exist)
};

Identity identify(const std::string& path) {
  Identity id;
  std::error_code ec;
  id.path = fs::weakly_canonical(fs::absolute(path, ec), ec).string();
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) id.file = std::make_pair(st.st_dev, st.st_ino);
  return id;
}

bool same(const Identity& a, const Identity& b) { return (a.file && b.file && *a.file == *b.file) || a.path == b.path; }

std::string described(const NamedFile& f) { return f.role + " " + f.path; }

}  // namespace

std::string write_failure(int error_number) {
  std::string why = std::strerror(error_number);
  if (!why.empty()) why[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(why[0])));
  if (error_number == ENOSPC || error_number == EDQUOT) why += " (the disk is full)";
  if (error_number == EFBIG) why += " (the file is larger than this system allows)";
  return why;
}

void write_checked(const std::string& path, std::string_view bytes, const std::string& shown) {
  const std::string& name = shown.empty() ? path : shown;
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw FileError(name + ": cannot open for writing: " + write_failure(errno));
  const char* data = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t w = ::write(fd, data, left);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int error = w < 0 ? errno : ENOSPC;
      ::close(fd);
      throw FileError(name + ": cannot write: " + write_failure(error));
    }
    data += w;
    left -= static_cast<std::size_t>(w);
  }
  if (::close(fd) != 0) throw FileError(name + ": cannot write: " + write_failure(errno));
}

namespace {

// Where a write to `path` lands: the file a symbolic link points to (the link stays a link), and
// never over something that is not a regular file (a device such as /dev/null, a pipe, a socket:
// renaming over it would replace it).
fs::path landing(const std::string& shown, const fs::path& path) {
  std::error_code ec;
  fs::path real = path;
  if (fs::is_symlink(path, ec)) real = fs::weakly_canonical(fs::absolute(path, ec), ec);
  const fs::file_status st = fs::status(real, ec);
  if (fs::exists(st) && fs::is_directory(st)) throw FileError(shown + ": cannot write: it is a directory");
  if (fs::exists(st) && !fs::is_regular_file(st))
    throw FileError(shown + ": cannot write: it is not a regular file (a device, pipe or socket); " +
                    "outputs are regular files");
  return real;
}

// The staged file takes the permissions of the file it replaces.
void keep_mode(const fs::path& staged, const fs::path& old) {
  struct stat st {};
  if (::stat(old.c_str(), &st) == 0) ::chmod(staged.c_str(), st.st_mode & 07777);
}

}  // namespace

void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write) {
  if (path.empty()) throw FileError("cannot write: the output's name is empty");
  if (fs::path(path).filename().empty()) throw FileError(path + ": cannot write: the path names no file");
  const fs::path target = landing(path, fs::path(path));
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw FileError(path + ": cannot write: the folder " + dir.string() + " does not exist");
  remove_leftovers(dir);
  const Staging staging(path, dir);
  const fs::path& temp = staging.folder();
  try {
    write((temp / target.filename()).string());
  } catch (const FileError& e) {
    // Name the real target, not the hidden folder (other errors keep their type and text).
    throw FileError(replace_all(e.what(), temp.string(), dir.string()), e.remedy());
  }
  const std::vector<fs::path> made = staged_files(temp, target.filename());
  // Every destination checked before the first rename (a companion file may be a link or a device).
  std::vector<fs::path> destinations;
  for (const fs::path& file : made)
    destinations.push_back(landing((dir / file.filename()).string(), dir / file.filename()));
  for (std::size_t i = 0; i < made.size(); ++i) {
    keep_mode(made[i], destinations[i]);
    sync_path(made[i], O_RDONLY);
  }
  for (std::size_t i = 0; i < made.size(); ++i) {
    fs::rename(made[i], destinations[i], ec);
    if (ec) throw FileError(destinations[i].string() + ": cannot write: " + ec.message());
  }
  sync_path(dir, O_RDONLY | O_DIRECTORY);
}

void write_file(const std::string& path, std::string_view bytes) {
  write_atomically(path, [&](const std::string& temporary) { write_checked(temporary, bytes, path); });
}

// A TetGen name stands for its pair: NAME.node, NAME.ele and NAME.face are read or written together.
std::vector<NamedFile> with_companions(const std::vector<NamedFile>& files) {
  std::vector<NamedFile> out;
  for (const NamedFile& f : files) {
    out.push_back(f);
    fs::path p(f.path);
    const std::string ext = lower(p.extension().string());
    if (ext != ".node" && ext != ".ele" && ext != ".face") continue;
    for (const char* other : {".node", ".ele", ".face"})
      if (ext != other) out.push_back({f.role, fs::path(p).replace_extension(other).string()});
  }
  return out;
}

void check_distinct(const std::vector<NamedFile>& given_inputs, const std::vector<NamedFile>& given_outputs) {
  const std::vector<NamedFile> inputs = with_companions(given_inputs), outputs = with_companions(given_outputs);
  std::vector<Identity> in_ids, out_ids;
  for (const NamedFile& f : inputs) in_ids.push_back(identify(f.path));
  for (const NamedFile& f : outputs) out_ids.push_back(identify(f.path));
  for (std::size_t o = 0; o < outputs.size(); ++o) {
    for (std::size_t i = 0; i < inputs.size(); ++i)
      if (same(out_ids[o], in_ids[i]))
        throw InvalidArgumentError(described(outputs[o]) + " is the input " + described(inputs[i]) +
                                   ": writing it would overwrite the input (choose another name)");
    for (std::size_t p = 0; p < o; ++p)
      if (outputs[p].role != outputs[o].role && same(out_ids[o], out_ids[p]))
        throw InvalidArgumentError(described(outputs[o]) + " is the same file as " + described(outputs[p]) +
                                   ": one would overwrite the other (choose two names)");
  }
}

void clean_up_on_signals() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_NODEFER;
  for (int s : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(s, &action, nullptr);
}

}  // namespace amesh::io
