#pragma once
/// The cut links of one cross-section: which populations of a fluid node come from
/// the wall, the exact wall fraction of each and the wall velocity it carries.
///
/// Channels are z-invariant, so the data of one slice (nx * ny nodes) serves every z.
/// A link q of node n is cut when the node it pulls from, n - c_q, is outside the
/// channel (or outside the box in a non-periodic direction).

#include "capflow/geometry/channel.hpp"

#include <cstdint>
#include <vector>

namespace capflow::geometry {

/// Node kinds of the slice; the fused kernel skips solid nodes.
enum class NodeKind : std::uint8_t { solid = 0, bulk = 1, boundary = 2 };

struct WallLinks {
    std::vector<std::uint8_t> kind;        ///< NodeKind per slice node
    std::vector<std::uint32_t> link_mask;  ///< bit q set: population q comes from the wall
    std::vector<std::int32_t> link_offset; ///< first link of the node in the arrays below
    std::vector<double> fraction;          ///< wall fraction s in (0, 1] per link
    std::vector<double> wall_velocity_z;   ///< wall velocity (z) per link
    long n_fluid = 0;                      ///< fluid nodes in the slice
    long n_boundary = 0;                   ///< fluid nodes with at least one cut link
    long n_links = 0;
};

WallLinks build_wall_links(const Channel& channel);

} // namespace capflow::geometry
