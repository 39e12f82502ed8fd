// Stage 5: what the engine gets for an importance mask (points, boundary segments, hole seeds).
#include "core/image/image_mesher.h"

#include <algorithm>
#include <array>
#include <limits>
#include <unordered_map>

#include "core/errors.h"
#include "core/image/error_driven.h"
#include "core/image/stage_support.h"

namespace amesh::image {

using namespace detail;

namespace {

// Builds the engine input for one importance mask: points, the boundary runs as segments (split at
// the points kept on them), the image rectangle (fill mode) and hole seeds (holes mode).
class RequestBuilder {
 public:
  RequestBuilder(const Image& image, const PixelDomain& d, const std::vector<std::uint8_t>& important,
                 const ImageMeshParams& params)
      : image_(image),
        d_(d),
        important_(important),
        w_(d.width),
        h_(d.height),
        holes_(params.remesh.mode == FillMode::Holes),
        // The error strategy's masks name their boundary points (kMaskBoundaryPoint): no contrast breaks a run.
        t_(params.strategy == Strategy::Error ? std::numeric_limits<float>::infinity()
                                              : static_cast<float>(channel_tolerance(params.threshold_percent))) {
    point_of_.reserve(d.boundary_count + 8);
  }

  void add_points() {
    for (int row = 0; row < h_; ++row) {
      const std::uint8_t* marks = important_.data() + index(0, row);
      for (int x = next_set(marks, 0, w_); x < w_; x = next_set(marks, x + 1, w_)) {
        const std::uint8_t mark = important_[index(x, row)];
        if (mark == 1) {
          new_point(x, row);  // interior: never on a segment
        } else if (mark >= 2) {
          const auto e = edges(x, row);
          const bool on_blocks = e[0] || e[1] || e[2] || e[3] || block(x, row) || block(x - 1, row) ||
                                 block(x, row - 1) || block(x - 1, row - 1);
          if (!on_blocks) {
            if (!holes_) add_point(x, row);  // a kept pixel in no 2x2 block: a point of its own
          } else if (breaking(x, row)) {
            add_point(x, row);
          }
        }
      }
    }
  }

  // Fill mode: the image rectangle as constraints, so the engine's domain is everything inside it
  // (the CDT splits these segments at the border points already inserted).
  void add_rectangle() {
    if (holes_) return;
    const Index corners[4] = {add_point(0, 0), add_point(w_ - 1, 0), add_point(w_ - 1, h_ - 1), add_point(0, h_ - 1)};
    for (int k = 0; k < 4; ++k) {
      if (corners[k] == corners[(k + 1) % 4]) continue;
      plc().segments.push_back(corners[k]);
      plc().segments.push_back(corners[(k + 1) % 4]);
    }
  }

  void add_horizontal_runs() {
    for (int row = 0; row < h_; ++row) {
      int run = -1;
      const std::uint8_t* on_boundary = d_.boundary.data() + index(0, row);
      for (int x = 0; x + 1 < w_; ++x) {
        if (!(on_boundary[x] & on_boundary[x + 1])) {  // a boundary edge joins two boundary vertices
          run = -1;
          x = next_set_both(on_boundary, on_boundary + 1, x + 1, w_ - 1) - 1;
          continue;
        }
        const bool edge = block(x, row - 1) != block(x, row);
        if (!edge) continue;
        if (run < 0) run = x;
        const bool continues = x + 2 < w_ && block(x + 1, row - 1) != block(x + 1, row);
        if (!continues || breaking(x + 1, row)) {
          segment(run, row, x + 1, row);
          run = continues ? x + 1 : -1;
        }
      }
    }
  }

  // Row by row (one open run per column) so that memory is read in order.
  void add_vertical_runs() {
    std::vector<int> column_run(static_cast<std::size_t>(w_), -1);
    for (int row = 0; row + 1 < h_; ++row) {
      const std::uint8_t* here = d_.boundary.data() + index(0, row);
      const std::uint8_t* below = here + w_;
      for (int x = 0; x < w_; ++x) {
        if (!(here[x] & below[x])) {
          const int next = next_set_both(here, below, x + 1, w_);
          std::fill(column_run.begin() + x, column_run.begin() + next, -1);
          x = next - 1;
          continue;
        }
        int& run = column_run[static_cast<std::size_t>(x)];
        const bool edge = block(x - 1, row) != block(x, row);
        if (!edge) continue;
        if (run < 0) run = row;
        const bool continues = row + 2 < h_ && block(x - 1, row + 1) != block(x, row + 1);
        if (!continues || breaking(x, row + 1)) {
          segment(x, run, x, row + 1);
          run = continues ? row + 1 : -1;
        }
      }
    }
  }

  // Holes mode: one seed inside each 4-connected component of missing blocks that the kept area
  // encloses. A component touching the image's border is open to the outside (no segment runs
  // along the border beside a missing block), so the engine leaves it out without a seed; a seed
  // there would only be reported as removing nothing.
  void add_hole_seeds() {
    if (!holes_ || w_ < 2 || h_ < 2) return;
    std::vector<std::uint8_t> seen(d_.blocks.size(), 0);
    std::vector<std::size_t> stack;
    const std::size_t bw = static_cast<std::size_t>(w_ - 1), bh = static_cast<std::size_t>(h_ - 1);
    for (std::size_t b = 0; b < d_.blocks.size(); ++b) {
      if (d_.blocks[b] || seen[b]) continue;
      const int bx = static_cast<int>(b % bw), br = static_cast<int>(b / bw);
      bool open = false;
      seen[b] = 1;
      stack.push_back(b);
      while (!stack.empty()) {
        const std::size_t c = stack.back();
        stack.pop_back();
        const std::size_t cx = c % bw, cy = c / bw;
        open |= cx == 0 || cy == 0 || cx + 1 == bw || cy + 1 == bh;
        auto visit = [&](std::size_t nb) {
          if (!d_.blocks[nb] && !seen[nb]) {
            seen[nb] = 1;
            stack.push_back(nb);
          }
        };
        if (cx > 0) visit(c - 1);
        if (cx + 1 < bw) visit(c + 1);
        if (cy > 0) visit(c - bw);
        if (c + bw < d_.blocks.size()) visit(c + bw);
      }
      if (open) continue;
      plc().holes.push_back(bx + 1.0);
      plc().holes.push_back(h_ - br - 1.0);
    }
  }

  engines::MeshRequest& request() { return request_; }

 private:
  Plc& plc() { return request_.input; }
  std::size_t index(int x, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(x);
  }
  bool block(int x, int row) const {
    return x >= 0 && row >= 0 && x < w_ - 1 && row < h_ - 1 && d_.blocks[d_.block_index(x, row)];
  }
  // Boundary edges at vertex (x, row): right, left, up, down.
  std::array<bool, 4> edges(int x, int row) const {
    const bool right = block(x, row - 1) != block(x, row);
    const bool left = block(x - 1, row - 1) != block(x - 1, row);
    const bool up = block(x - 1, row - 1) != block(x, row - 1);
    const bool down = block(x - 1, row) != block(x, row);
    return {right, left, up, down};
  }
  // Whether a boundary vertex ends a straight run: a corner, a contrast above the threshold, or a
  // point the mask names.
  bool breaking(int x, int row) const {
    const std::size_t i = index(x, row);
    if (important_[i] == kMaskBoundaryPoint || d_.contrast_at(i) > t_) return true;
    const auto e = edges(x, row);
    const bool straight_h = e[0] && e[1] && !e[2] && !e[3];
    const bool straight_v = !e[0] && !e[1] && e[2] && e[3];
    return !straight_h && !straight_v;
  }
  Index new_point(int x, int row) {
    const auto c = pixel_center(image_, x, row);
    const auto id = static_cast<Index>(plc().points.size() / 2);
    plc().points.push_back(c[0]);
    plc().points.push_back(c[1]);
    return id;
  }
  // Point ids of the pixels that segments refer to (boundary vertices and corners); interior
  // points are never looked up, so a small map does instead of an image-sized array.
  Index add_point(int x, int row) {
    const auto [it, inserted] = point_of_.try_emplace(index(x, row), 0);
    if (inserted) it->second = new_point(x, row);
    return it->second;
  }
  void segment(int x0, int r0, int x1, int r1) {
    plc().segments.push_back(add_point(x0, r0));
    plc().segments.push_back(add_point(x1, r1));
  }

  const Image& image_;
  const PixelDomain& d_;
  const std::vector<std::uint8_t>& important_;
  const int w_, h_;
  const bool holes_;
  const float t_;
  std::unordered_map<std::size_t, Index> point_of_;
  engines::MeshRequest request_;
};

}  // namespace

engines::MeshRequest remesh_request(const Image& image, const PixelDomain& d,
                                    const std::vector<std::uint8_t>& important, const ImageMeshParams& params) {
  if (important.size() != d.kept.size()) throw InvalidArgumentError("importance mask does not match the image");
  RequestBuilder builder(image, d, important, params);
  engines::MeshRequest& request = builder.request();
  request.triangulation = engines::Triangulation::Constrained;
  request.min_angle = params.remesh.min_angle;
  request.max_size = params.remesh.max_area;
  // The points are pixel centres: fewer than two triangles per pixel, so the budget is at least
  // that (a 100-megapixel image is not refused).
  request.max_cells = std::max(request.max_cells, 2 * image.pixel_count() + 1024);
  request.input.dimension = 2;
  builder.add_points();
  builder.add_rectangle();
  builder.add_horizontal_runs();
  builder.add_vertical_runs();
  builder.add_hole_seeds();
  return std::move(request);
}

}  // namespace amesh::image
