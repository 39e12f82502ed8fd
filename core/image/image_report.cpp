#include "core/image/image_report.h"

#include <cmath>
#include <cstdio>

namespace amesh::image {

std::string colour_text(const Rgba& c) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "#%02X%02X%02X%02X", static_cast<int>(std::lround(c[0])),
                static_cast<int>(std::lround(c[1])), static_cast<int>(std::lround(c[2])),
                static_cast<int>(std::lround(c[3])));
  return buffer;
}

report::Node report_node(const ImageMeshReport& r) {
  using report::Node;
  Node n = Node::map();
  n.set("strategy", strategy_name(r.strategy)).set("vertex_colours", vertex_colours_name(r.colours));
  if (r.strategy == Strategy::Error) {
    if (r.budget)
      n.set("vertex_budget", r.budget);
    else
      n.set("psnr_target", r.psnr_target);
    n.set("boundary_vertices_initial", r.greedy_initial).set("greedy_psnr_sampled", r.greedy_psnr);
    n.set("search_meshes", r.search_meshes).set("quality_insertion", r.quality_insertion);
  }
  n.set("width", r.width).set("height", r.height).set("pixels", r.pixels);
  n.set("kept_pixels", r.kept_pixels).set("raw_vertices", r.kept_pixels).set("raw_triangles", r.raw_triangles);
  n.set("boundary_vertices", r.boundary_vertices);
  n.set("important_before_thinning", r.important_before).set("important_after_thinning", r.important_after);
  n.set("engine_points", r.input_points).set("constraints", r.constraints);
  n.set("vertices", r.vertices).set("triangles", r.triangles).set("steiner_points", r.steiner_points);
  n.set("ignored_triangles", r.ignored_triangles);
  n.set("min_angle", r.min_angle);
  n.set("quality", report::summary_node(r.quality));
  n.set("psnr_db", r.fidelity.psnr_db).set("mse", r.fidelity.mse);
  n.set("compared_pixels", r.fidelity.compared_pixels).set("uncovered_pixels", r.fidelity.uncovered_pixels);
  n.set("compression", r.compression);
  if (r.background) n.set("auto_background", colour_text(*r.background));
  n.set("engine", r.engine.engine).set("engine_options", r.engine.options);
  Node seconds = Node::map();
  seconds.set("classify", r.times.classify).set("importance", r.times.importance).set("thinning", r.times.thinning);
  seconds.set("remesh", r.times.remesh).set("engine", r.engine.seconds).set("colour_and_fidelity", r.times.colour);
  n.set("seconds", std::move(seconds));
  n.set("warnings", Node(r.warnings));
  return n;
}

}  // namespace amesh::image
