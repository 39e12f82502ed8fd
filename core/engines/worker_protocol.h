// The worker's message format, shared by the caller (worker_process.cpp) and the worker
// (worker_side.cpp): a job is the magic, the engine, the operation, the memory budget, the
// request and for a refinement the mesh; a reply is its length (8 bytes) followed by 'R' and a
// result, or by an error's kind, its remedy digit and its message. Internal to core/engines.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "core/engines/mesher.h"
#include "core/volume/volume.h"

namespace amesh::engines::protocol {

// Writes all of `data` to `fd`, retrying on interrupts; gives up silently on an error (the reader
// then sees a truncated message).
void write_all(int fd, const char* data, std::size_t n);

// The message of a job that passed its memory budget.
std::string over_budget_message(const std::string& what, std::size_t memory_budget);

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

void put_mesh(Writer& w, const Mesh& m);
Mesh get_mesh(Reader& r);
void put_request(Writer& w, const MeshRequest& q);
MeshRequest get_request(Reader& r);
void put_result(Writer& w, const MeshResult& result);
MeshResult get_result(Reader& r);
void put_volume(Writer& w, const volume::Volume& v);
volume::Volume get_volume(Reader& r);

constexpr char kJobMagic[] = "amesh-worker-job-3";  // (3: replies carry their length; 2: a remedy digit)
enum class Operation : std::uint64_t { Mesh = 1, Refine = 2, Volume = 3 };

}  // namespace amesh::engines::protocol
