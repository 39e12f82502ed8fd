// Image meshing (DOMAIN.md section 7, the thesis' section 5.1): an image becomes a triangle mesh
// whose vertices are the pixels where the colour changes, thinned to lines, remeshed by a
// constrained Delaunay engine.
//
// The stages are separate functions on plain data so that callers can cache them; ImagePipeline
// does that: moving the threshold recomputes the importance mask and thinning only, not the pixel
// classification (which depends on the ignored layers) nor the decoding.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <type_traits>
#include <utility>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "core/engines/mesher.h"
#include "core/image/image.h"
#include "core/mesh.h"
#include "core/quality.h"

namespace amesh::image {

// A colour layer to ignore: a pixel is ignored when every compared channel lies within
// tolerance_percent * 256 / 100 of the colour. Without alpha (has_alpha false) only RGB is compared.
struct IgnoreLayer {
  Rgba colour{0, 0, 0, 255};
  bool has_alpha = false;
  double tolerance_percent = 0.0;
  bool operator==(const IgnoreLayer&) const = default;
};

// Parses "#RRGGBB", "#RRGGBBAA", optionally followed by "~TOL" or "~TOL%" (default tolerance 0).
// Throws InvalidArgumentError saying what is wrong.
IgnoreLayer parse_ignore_layer(std::string_view text);
// The inverse: "#RRGGBB[AA]~TOL%".
std::string format_ignore_layer(const IgnoreLayer& layer);

struct LayerOptions {
  std::vector<IgnoreLayer> ignore;
  bool ignore_transparent = true;          // pixels with alpha 0 are ignored
  bool auto_background = false;            // ignore the border colour when the border is uniform
  double auto_background_tolerance = 2.0;  // percent, both for "uniform" and for the ignored layer
  bool operator==(const LayerOptions&) const = default;
};

// Stage 2: which pixels are kept, which kept pixels lie on the raw mesh's boundary, and each kept
// pixel's contrast (the largest channel difference to an adjacent kept pixel of the raw mesh:
// left, right, up, down and the two neighbours along the split diagonal, top-left to bottom-right).
// The raw mesh (one vertex per kept pixel, two triangles per 2x2 block of kept pixels) is implicit
// in these arrays: it is never built as a Mesh.
// An allocator that leaves new elements of trivial types uninitialised: the per-pixel arrays are
// written in full by parallel passes, so zero-filling them first (single-threaded) is wasted time.
template <class T>
struct UninitialisedAllocator : std::allocator<T> {
  template <class U>
  struct rebind {
    using other = UninitialisedAllocator<U>;
  };
  UninitialisedAllocator() = default;
  template <class U>
  UninitialisedAllocator(const UninitialisedAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <class T>
using PixelArray = std::vector<T, UninitialisedAllocator<T>>;

struct PixelDomain {
  int width = 0;
  int height = 0;
  PixelArray<std::uint8_t> kept;       // 1 per pixel: not ignored
  PixelArray<std::uint8_t> boundary;   // kept and on the image border or next to an ignored pixel
  PixelArray<std::uint8_t> blocks;     // (width-1) * (height-1): 2x2 block (x..x+1, row..row+1) all kept
  PixelArray<float> contrast;          // per pixel; 0 for ignored pixels (images in the float store)
  PixelArray<std::uint8_t> contrast8;  // the same for images in the byte store (whole numbers 0..255)
  std::size_t kept_count = 0;
  std::size_t boundary_count = 0;
  std::size_t raw_triangles = 0;   // 2 * complete blocks
  std::optional<Rgba> background;  // the colour auto_background ignored, if it did
  float contrast_at(std::size_t i) const { return contrast8.empty() ? contrast[i] : static_cast<float>(contrast8[i]); }
  std::size_t block_index(int x, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width - 1) + static_cast<std::size_t>(x);
  }
};

PixelDomain classify_pixels(const Image& image, const LayerOptions& options);

// Stage 3: the important vertices: boundary pixels and pixels whose contrast exceeds
// t = threshold_percent * 256 / 100. Values: 0 no, 1 important, 2 boundary (always important).
// Throws InvalidArgumentError unless 0 <= threshold_percent <= 100.
std::vector<std::uint8_t> important_vertices(const PixelDomain& domain, double threshold_percent);

// Stage 4: `iterations` rounds of symmetric topology-preserving thinning (Zhang-Suen's two
// sub-iterations, each deletion re-checked against the deletions already made so that no band
// is broken and no 2x2 square vanishes) of the important vertices that are not boundary vertices.
// A band two vertices wide (a sharp edge: each side carries one of the two colours) is not peeled,
// so thick bands end as their middle line (odd widths) or middle two lines (even widths).
// Returns the number of iterations that removed something.
int thin(std::vector<std::uint8_t>& important, int width, int height, int iterations);

std::size_t count_important(const std::vector<std::uint8_t>& important);

enum class FillMode {
  Fill,   // also triangulate the ignored areas: one mesh over the whole image rectangle
  Holes,  // leave the ignored areas out
};
std::string_view fill_mode_name(FillMode mode);
FillMode parse_fill_mode(std::string_view name);

// The vertex colours of the output (and of its fidelity): sampled from the image at the vertices,
// or fitted by least squares (the colours whose linear interpolation is closest to the image over
// the compared pixels). Auto: sampled for the threshold strategy (the thesis' method), fitted for the
// error-driven one.
enum class VertexColours { Auto, Sampled, Fitted };
std::string_view vertex_colours_name(VertexColours colours);
VertexColours parse_vertex_colours(std::string_view name);

struct RemeshOptions {
  FillMode mode = FillMode::Fill;
  VertexColours colours = VertexColours::Auto;
  double min_angle = 0.0;  // degrees; 0: no bound (plain constrained Delaunay)
  double max_area = 0.0;   // square pixels; 0: no bound
  std::string engine = "cgal2d";
  int classes = 0;  // > 0: k-means colour classes of the triangles become region ids 1..classes
};

// Which pixels become vertices. Threshold: the thesis' method (contrast above a threshold, thinned).
// Error: greedy insertion of the worst-reproduced pixel (error_driven.h) up to a vertex budget or
// until a PSNR target is reached.
enum class Strategy { Threshold, Error };
std::string_view strategy_name(Strategy strategy);
Strategy parse_strategy(std::string_view name);

struct ImageMeshParams {
  LayerOptions layers;
  Strategy strategy = Strategy::Threshold;
  double threshold_percent = 4.0;  // threshold strategy
  int thinning_iterations = 0;     // threshold strategy; the thesis used 3; each iteration costs fidelity (see README)
  // Error strategy: exactly one of the two. `vertices` counts every vertex of the mesh (the boundary's
  // too); `psnr_db` asks for the fewest vertices (within kPsnrSearchTolerance) whose mesh reaches
  // it. Under quality bounds (remesh.min_angle, max_area) the pixels are chosen on the quality mesh
  // itself, Steiner points count, and the budget is an upper bound (a prefix of the chosen
  // pixels, found by bisection, whose mesh stays within it).
  std::size_t vertices = 0;
  double psnr_db = 0.0;
  // Error strategy without quality bounds: the greedy triangulation itself, improved by
  // data-dependent edge flips, instead of the engine's constrained Delaunay triangulation of the
  // chosen pixels (quality bounds always go to the engine, whose refinement needs Delaunay). Under
  // quality bounds: the engine's mesh polished (vertex positions optimised, edges flipped, both
  // within the bounds) instead of as it is.
  bool flips = true;
  RemeshOptions remesh;
};

// The PSNR target's search stops when the bracket [fails, reaches] is at most this fraction of the
// vertices (or 8 vertices): the result has at most that many vertices to spare.
constexpr double kPsnrSearchTolerance = 0.01;

struct StageTimes {
  // Seconds. remesh: building the engine's input and the engine; colour: vertex and triangle
  // colours, classes and the fidelity (one pass over the pixels).
  double classify = 0, importance = 0, thinning = 0, remesh = 0, colour = 0;
  double after_decoding() const { return classify + importance + thinning + remesh + colour; }
};

// The mesh's colours (vertex colours interpolated linearly) rasterised back onto the pixel grid and
// compared with the image over the kept pixels; computed by remesh_image.
constexpr double kExactMse = 1e-12;  // squared levels; below it a mesh counts as exact (PSNR +inf)
struct Fidelity {
  double psnr_db = 0.0;  // over compared pixels, RGB, 8-bit peak; +inf when identical
  double mse = 0.0;
  std::size_t compared_pixels = 0;   // kept pixels whose centre the mesh covers
  std::size_t uncovered_pixels = 0;  // kept pixels outside the mesh (holes mode: pixels in no 2x2 block)
};

struct ImageMeshReport {
  Strategy strategy = Strategy::Threshold;
  VertexColours colours = VertexColours::Sampled;  // what the output's colours are (never Auto)
  std::size_t budget = 0;                          // error strategy: the vertex budget asked for (0: a PSNR target)
  double psnr_target = 0.0;                        // error strategy: the PSNR target asked for (0: a budget)
  std::size_t greedy_initial = 0;                  // error strategy: vertices of the boundary triangulation
  double greedy_psnr = 0.0;  // error strategy: the greedy run's PSNR with sampled colours (NaN under quality bounds)
  std::size_t search_meshes = 0;   // error strategy: meshes made (PSNR target's search; insertion under quality bounds)
  bool quality_insertion = false;  // error strategy under quality bounds: pixels chosen on the quality mesh
  int width = 0, height = 0;
  std::size_t pixels = 0;
  std::size_t kept_pixels = 0;  // = raw vertices
  std::size_t raw_triangles = 0;
  std::size_t boundary_vertices = 0;
  std::size_t important_before = 0;  // after stage 3 (boundary included); error strategy: pixels chosen
  std::size_t important_after = 0;   // after thinning
  std::size_t input_points = 0;      // points given to the engine (collinear boundary runs dropped)
  std::size_t constraints = 0;       // boundary segments given to the engine
  std::size_t vertices = 0, triangles = 0, steiner_points = 0;
  std::size_t ignored_triangles = 0;  // fill mode: triangles over ignored pixels (the kIgnoredAttribute flag)
  double min_angle = 0.0;             // smallest angle of the output, degrees
  QualitySummary quality;             // shape quality of the output triangles
  Fidelity fidelity;
  double compression = 0.0;  // pixels / output vertices
  std::optional<Rgba> background;
  engines::MeshReport engine;
  StageTimes times;
  std::vector<std::string> warnings;
};

struct ImageMeshResult {
  Mesh mesh;  // 2D triangles; vertex and cell attribute "color" (RGBA 0..255)
  ImageMeshReport report;
};

// What stage 6 gives the engine: the kept points (important vertices, minus boundary vertices
// inside straight boundary runs), the raw mesh's boundary as segments, hole seeds (holes mode), the
// image rectangle (fill mode) and the quality bounds.
engines::MeshRequest remesh_request(const Image& image, const PixelDomain& domain,
                                    const std::vector<std::uint8_t>& important, const ImageMeshParams& params);

// The cell budget of image meshing: a size bound (max_area, square pixels) asking for more than
// engines::MeshRequest::kDefaultMaxCells triangles over the image is refused before any work
// (InvalidArgumentError with the estimate), as mesh and remesh refuse theirs.
void check_size_bound(const Image& image, const RemeshOptions& options);

// Stages 5-8 for a given importance mask: remesh, colours, classes, fidelity.
ImageMeshResult remesh_image(const Image& image, const PixelDomain& domain, const std::vector<std::uint8_t>& important,
                             const ImageMeshParams& params, const engines::CancelFlag* cancel = nullptr,
                             Progress* progress = nullptr);

// Stages 7-8 for a triangle mesh over the pixel centres made without the engine (the error
// strategy's data-dependent triangulation): colours, fidelity, classes; `made` describes how it was
// made (the report's engine section).
ImageMeshResult colour_image_mesh(const Image& image, const PixelDomain& domain,
                                  const std::vector<std::uint8_t>& important, const ImageMeshParams& params, Mesh mesh,
                                  const engines::MeshReport& made, const engines::CancelFlag* cancel = nullptr,
                                  Progress* progress = nullptr);

// Least-squares vertex colours of a 2D mesh over the image (VertexColours::Fitted): the RGBA
// colours minimising the squared differences between their linear interpolation and the image over
// the kept pixels the mesh covers, each pixel counted once (conjugate gradients on the normal
// equations; a vertex no such pixel supports keeps its colour from `sampled`), clamped to 0..255.
// `sampled`: 4 values per vertex.
std::vector<double> fit_vertex_colours(const Image& image, const PixelDomain& domain, const Mesh& mesh,
                                       const std::vector<double>& sampled);

class GreedyInserter;
// The error strategy's stages 5-8: the greedy mesh with params.vertices vertices, or the fewest
// (within kPsnrSearchTolerance) whose mesh reaches params.psnr_db, inserting as far as needed.
// `mask` (optional) receives the importance mask of the result.
ImageMeshResult mesh_error_driven(const Image& image, const PixelDomain& domain, GreedyInserter& greedy,
                                  const ImageMeshParams& params, const engines::CancelFlag* cancel = nullptr,
                                  Progress* progress = nullptr, std::vector<std::uint8_t>* mask = nullptr);

// mesh_error_driven under quality bounds (params.remesh.min_angle or max_area): rounds of insertion
// judged on the engine's quality mesh, then the prefix of the chosen pixels that fits the budget
// (Steiner points included) or reaches the target (quality_insertion.cpp).
ImageMeshResult mesh_error_driven_quality(const Image& image, const PixelDomain& domain, const GreedyInserter& greedy,
                                          const ImageMeshParams& params, const engines::CancelFlag* cancel,
                                          Progress* progress, std::vector<std::uint8_t>* mask);

// The whole pipeline in one call.
// `progress` (optional) gets the stage names and fractions; its cancel flag counts like `cancel`.
ImageMeshResult mesh_image(const Image& image, const ImageMeshParams& params,
                           const engines::CancelFlag* cancel = nullptr, Progress* progress = nullptr);

// The result of stages 3 and 4: the mask after thinning, the counts before and after, the times.
struct MaskStage {
  std::vector<std::uint8_t> mask;
  std::size_t before = 0, after = 0;
  double importance = 0.0, thinning = 0.0;  // seconds
};

// Caches the stages by their inputs. Not thread-safe; one per image and caller.
class ImagePipeline {
 public:
  explicit ImagePipeline(Image image);
  ~ImagePipeline();
  ImagePipeline(const ImagePipeline&) = delete;  // the inserter refers to the image and domain
  ImagePipeline& operator=(const ImagePipeline&) = delete;
  const Image& image() const { return image_; }
  // Stage 2 for these layers (recomputed only when they change).
  const PixelDomain& domain(const LayerOptions& layers);
  // Stages 3 and 4 (recomputed when the layers, threshold or iterations change). Error strategy:
  // the greedy prefix with params.vertices vertices, or the one whose running PSNR (sampled
  // colours) reaches params.psnr_db; the inserter is kept for the layers and mode, so a new budget
  // only inserts further or takes a shorter prefix.
  const std::vector<std::uint8_t>& important(const ImageMeshParams& params);
  // Error strategy: important() inserts for at most about this long (0: no limit) and then returns
  // the prefix it reached, with insertion_pending() true until a later call gets there (the studio
  // keeps its overlay going without freezing on a budget of millions).
  void set_insertion_time_limit(double seconds) { insertion_time_limit_ = seconds; }
  bool insertion_pending() const { return insertion_pending_; }
  // The importance mask of the last run (for either strategy).
  const std::vector<std::uint8_t>& last_mask() const { return last_error_ ? error_mask_ : mask_.mask; }
  // The greedy inserter for these layers and mode (made when they change).
  GreedyInserter& greedy(const ImageMeshParams& params);
  // Error strategy: the fewest vertices a mesh can have (the boundary's; under quality bounds its
  // quality mesh's, Steiner points included), the smallest budget run() takes.
  std::size_t smallest_budget(const ImageMeshParams& params);
  // Counts before and after thinning for the cached mask.
  std::size_t important_before() const { return mask_.before; }
  std::size_t important_after() const { return mask_.after; }
  // Everything; stage times of cached stages are 0.
  ImageMeshResult run(const ImageMeshParams& params, const engines::CancelFlag* cancel = nullptr,
                      Progress* progress = nullptr);
  // The times of the cached stages when they were computed, and of the last run's later stages.
  StageTimes last_times() const;

 private:
  Image image_;
  std::optional<LayerOptions> layers_;
  PixelDomain domain_;
  double classify_seconds_ = 0.0;
  std::optional<std::pair<double, int>> mask_key_;
  MaskStage mask_;
  StageTimes times_;
  std::unique_ptr<GreedyInserter> greedy_;
  FillMode greedy_mode_ = FillMode::Fill;
  std::uint64_t greedy_made_ = 0;  // inserters made so far (a new one invalidates smallest_)
  using SmallestKey = std::tuple<std::uint64_t, double, double, std::string>;
  std::optional<std::pair<SmallestKey, std::size_t>> smallest_;
  std::vector<std::uint8_t> error_mask_;
  bool last_error_ = false;
  double insertion_time_limit_ = 0.0;
  bool insertion_pending_ = false;
  template <class F>
  decltype(auto) guarded(F&& insert);
};

// The rate-distortion sweep's rules, shared by `amesh image --sweep-vertices` and the studio's
// curves. The budgets meshed: each at least `smallest` (ImagePipeline::smallest_budget), repeats
// in a row dropped, in the order given.
std::vector<std::size_t> sweep_budgets(const std::vector<std::size_t>& wanted, std::size_t smallest);
// Whether a sweep may stop after the mesh made for `budget`: it is exact already, so larger
// budgets give the same mesh. (Under quality bounds the budget is an upper bound, Steiner points
// counted, so fewer vertices than asked alone do not say it.)
bool sweep_exhausted(const ImageMeshReport& report, std::size_t budget);

}  // namespace amesh::image
