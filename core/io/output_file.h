// Every file the programs write goes through here: meshes, images, CSV, JSON, histories, frames,
// masks. A write either replaces the target completely or leaves the old file as it was:
//   - the content is written to a hidden folder beside the target (.amesh-write-<pid>-XXXXXX),
//     every write checked (a full disk is an error naming the file, never a short file), the
//     files flushed to the disk (fsync) and only then renamed over their targets, the folder
//     flushed after the renames;
//   - a folder left by a process that was killed (SIGKILL cannot be caught) is removed by the next
//     write into the same folder; the front ends call clean_up_on_signals() so that SIGINT,
//     SIGTERM and SIGHUP during a write remove the partial files before the process ends.
// (O_TMPFILE + linkat would leave nothing even after SIGKILL, but VTK's and OpenImageIO's writers
// take a path, not a descriptor.)
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace amesh::io {

// Writes atomically: `write` gets a path with the same file name in a fresh hidden folder beside
// `path`, and may make more files there (a .node beside an .ele); only when it returns are they
// renamed into place. Throws FileError naming `path`.
void write_atomically(const std::string& path, const std::function<void(const std::string& temporary)>& write);

// `bytes` as the file `path`, atomically (the common case of write_atomically).
void write_file(const std::string& path, std::string_view bytes);

// Writes `bytes` to `path` (a new file, e.g. the temporary of write_atomically), checking every
// write and the close; FileError naming `shown` (default: `path`) with the reason ("the disk is
// full").
void write_checked(const std::string& path, std::string_view bytes, const std::string& shown = {});

// The reason of a failed write (errno) in words, e.g. "no space left on device (the disk is full)".
std::string write_failure(int error_number);

// A named file of a command: its role ("IN", "-o", "--history") and its path.
struct NamedFile {
  std::string role;
  std::string path;
};
// Refuses (InvalidArgumentError) an output that is one of the inputs or another output: the same
// path, or the same file through a link or another spelling. Outputs that do not exist yet are
// compared by their folder's real path and their name.
void check_distinct(const std::vector<NamedFile>& inputs, const std::vector<NamedFile>& outputs);

// Installs handlers for SIGINT, SIGTERM and SIGHUP that remove the partial files of writes in
// progress and then end the process by the same signal (its exit status says so). For programs'
// main functions; a library never calls it.
void clean_up_on_signals();

}  // namespace amesh::io
