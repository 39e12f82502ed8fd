// Polish of an image's quality mesh within its bounds (a minimum angle, a largest area):
// data-dependent edge flips and vertex-position optimisation, both keeping the engine input's
// segments (internal to core/image, used by quality_insertion.cpp).
#pragma once

#include <cstdint>
#include <unordered_set>

#include "core/engines/mesher.h"
#include "core/image/image_mesher.h"

namespace amesh::image::detail {

// The key of the undirected edge (a, b).
std::uint64_t edge_key(Index a, Index b);

// The mesh's edges on the engine input's segments (pieces of split segments included).
std::unordered_set<std::uint64_t> constrained_edges(const Mesh& mesh, const engines::MeshRequest& request);

// Edge flips that lower the squared error and keep the bounds and the constrained edges; returns
// the number of flips.
std::size_t quality_flips(const Image& image, const PixelDomain& d, Mesh& mesh, double min_angle, double max_area,
                          const std::unordered_set<std::uint64_t>& constrained, const engines::CancelFlag* cancel);

// Vertex moves (with their least-squares colours) that lower the squared error and keep the
// bounds; returns the number of moves.
std::size_t quality_smoothing(const Image& image, const PixelDomain& d, Mesh& mesh, double min_angle, double max_area,
                              const std::unordered_set<std::uint64_t>& constrained, int sweeps,
                              const engines::CancelFlag* cancel);

}  // namespace amesh::image::detail
