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
    /// The i-th cell of the rectangle in a range of slices (x fastest, then y, then the
    /// slice), i < 2^32: its slice within the range and its slice node x + nx y, from
    /// two 32-bit divisions.
    struct Place {
        std::uint32_t slice;
        Index slice_node;
    };
    CAPFLOW_HD Place place(std::uint32_t i, int nx) const
    {
        const auto per_slice = static_cast<std::uint32_t>(n_nodes());
        const std::uint32_t slice = i / per_slice, in_slice = i - slice * per_slice;
        const auto width = static_cast<std::uint32_t>(n_x);
        const std::uint32_t row = in_slice / width;
        const auto x = static_cast<Index>(x_first) + (in_slice - row * width);
        return {slice, x + static_cast<Index>(nx) * (y_first + static_cast<Index>(row))};
    }
    bool operator==(const SliceRect&) const = default;
};

} // namespace capflow
