#pragma once
/// A rectangle of a lattice's cross-section: the nodes x_first .. x_first + n_x - 1 by
/// y_first .. y_first + n_y - 1 of every slice in a range. The part of the slices that
/// a capsule's stencils can reach: its velocity is computed and its force field written
/// there only (on the paper's tube about a quarter of the cross-section).

#include "capflow/core/config.hpp"

#include <cstdint>

namespace capflow {

struct SliceRect {
    int x_first = 0, n_x = 0, y_first = 0, n_y = 0;

    static SliceRect whole(int nx, int ny) { return {0, nx, 0, ny}; }
    CAPFLOW_HD Index n_nodes() const { return static_cast<Index>(n_x) * n_y; }
    CAPFLOW_HD bool contains(int x, int y) const
    {
        return x >= x_first && x < x_first + n_x && y >= y_first && y < y_first + n_y;
    }
    /// Slice node (x + nx y) of the i-th node of the rectangle (x fastest), i < 2^32.
    CAPFLOW_HD Index slice_node(std::uint32_t i, int nx) const
    {
        const auto row = i / static_cast<std::uint32_t>(n_x);
        const auto x = static_cast<Index>(x_first) + (i - row * static_cast<std::uint32_t>(n_x));
        return x + static_cast<Index>(nx) * (y_first + static_cast<Index>(row));
    }
    bool operator==(const SliceRect&) const = default;
};

} // namespace capflow
