// Error-driven image meshing (the second strategy beside the thesis' threshold method): greedy
// insertion (Garland & Heckbert 1995, on RGB). Starting from the domain's boundary (what the
// threshold method also keeps: the image rectangle, or the outline of the non-ignored area), the
// pixel whose colour the current triangulation reproduces worst is inserted next, the triangulation
// is kept constrained Delaunay, and only the triangles the insertion made are scanned again.
//
// The insertion order is the result: every prefix of it is the greedy mesh with that many
// vertices, so a vertex budget, a fidelity target and a rate-distortion sweep all read the same
// sequence. The mesh itself (engine, quality bounds, fitted colours, fidelity) is made from a
// prefix by the same stages as the threshold method's (remesh_image).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/engines/mesher.h"
#include "core/image/image.h"
#include "core/mesh.h"

namespace amesh::image {

struct PixelDomain;
struct ImageMeshParams;

// Values of an importance mask (important_vertices uses 0..2): 3 marks a boundary pixel that
// must stay a point of the engine input even inside a straight boundary run.
constexpr std::uint8_t kMaskBoundaryPoint = 3;

class GreedyInserter {
 public:
  // The image and domain (classify_pixels) must outlive the inserter; of the parameters the fill
  // mode counts (the layers made the domain). Builds the boundary's constrained Delaunay triangulation and scans it.
  GreedyInserter(const Image& image, const PixelDomain& domain, const ImageMeshParams& params);
  ~GreedyInserter();
  GreedyInserter(const GreedyInserter&) = delete;
  GreedyInserter& operator=(const GreedyInserter&) = delete;

  // Constraint segments of the boundary triangulation.
  std::size_t outline_segments() const;
  // Vertices of the boundary triangulation (the smallest mesh) and of the current one.
  std::size_t initial_count() const;
  std::size_t vertex_count() const;
  // True when no compared pixel differs from the triangulation's colours any more.
  bool exhausted() const;
  // Inserts until the triangulation has `vertices` vertices (or is exhausted). Polls `cancel`; with
  // `seconds` > 0 stops after about that long and returns false (call again to go on).
  bool insert_until_count(std::size_t vertices, const engines::CancelFlag* cancel = nullptr, double seconds = 0);
  // Inserts until the running PSNR (sampled vertex colours, each compared pixel counted once)
  // reaches `psnr_db`, or the triangulation is exhausted or has `max_vertices` vertices.
  bool insert_until_psnr(double psnr_db, std::size_t max_vertices, const engines::CancelFlag* cancel = nullptr,
                         double seconds = 0);
  // An exception other than Cancelled from an insertion (memory) leaves the inserter inconsistent:
  // throw it away then (ImagePipeline does).
  // The running PSNR of the current triangulation (vertex colours sampled at their pixels), and of
  // the prefix with `vertices` vertices (initial_count() .. vertex_count()).
  double running_psnr() const;
  double running_psnr(std::size_t vertices) const;
  // The smallest prefix whose running PSNR reaches `psnr_db` (vertex_count() when none does).
  std::size_t prefix_reaching(double psnr_db) const;
  // The importance mask of the prefix with `vertices` vertices (initial_count() .. vertex_count()):
  // 2 on every boundary pixel, 1 on inserted interior pixels, kMaskBoundaryPoint on inserted
  // boundary pixels.
  std::vector<std::uint8_t> mask(std::size_t vertices) const;
  // The triangulation of the prefix with `vertices` vertices (its faces in the domain, counter-
  // clockwise; vertices at pixel centres), optionally improved by data-dependent edge flips (their
  // count in `flips`). Polls `cancel`.
  Mesh triangulation(std::size_t vertices, bool data_dependent, std::size_t* flips = nullptr,
                     const engines::CancelFlag* cancel = nullptr) const;
  // Pixel indices (row * width + x) in insertion order, after the initial ones.
  const std::vector<std::uint32_t>& order() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace amesh::image
