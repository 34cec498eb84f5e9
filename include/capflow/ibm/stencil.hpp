#pragma once
/// The cells a membrane node's delta stencil covers on the lattice this rank stores.

#include "capflow/core/config.hpp"
#include "capflow/core/vec3.hpp"
#include "capflow/ibm/delta.hpp"

namespace capflow::ibm {

/// The global lattice and the part of it this rank stores: global slices z_begin ..
/// z_begin + nz_local - 1, held at local slices ghost .. ghost + nz_local - 1 of an
/// array of nz_local + 2 ghost slices. Stencil cells of other ranks are skipped: each
/// rank adds its part (the interpolations of all ranks are summed by the caller).
struct LatticeGrid {
    int nx = 1, ny = 1, nz = 1;
    bool periodic_x = false;
    int z_begin = 0;
    int nz_local = -1; ///< -1: the whole lattice
    int ghost = 0;

    CAPFLOW_HD int local_count() const { return nz_local < 0 ? nz : nz_local; }
    CAPFLOW_HD Index n_cells() const
    {
        return static_cast<Index>(nx) * ny * (local_count() + 2 * ghost);
    }
    /// Local slice of global slice z (any integer, wrapped), or -1 if not held here.
    CAPFLOW_HD int local_slice(int z) const
    {
        int k = z % nz;
        k += k < 0 ? nz : 0;
        const int local = k - z_begin;
        return local >= 0 && local < local_count() ? local + ghost : -1;
    }
};

/// i modulo n in [0, n).
CAPFLOW_HD inline int wrap(int i, int n)
{
    const int r = i % n;
    return r < 0 ? r + n : r;
}

/// Calls visit(cell, weight) for every cell of the node's stencil inside the box.
template <class Visit>
CAPFLOW_HD inline void for_stencil(DeltaKind kind, const LatticeGrid& g, const Vec3& p, Visit visit)
{
    const DeltaStencil sx = delta_stencil(kind, p.x), sy = delta_stencil(kind, p.y),
                       sz = delta_stencil(kind, p.z);
    double wx[4], wy[4], wz[4];
    for (int a = 0; a < 4; ++a) {
        wx[a] = a < sx.count ? delta_weight(kind, sx.first + a - p.x) : 0.0;
        wy[a] = a < sy.count ? delta_weight(kind, sy.first + a - p.y) : 0.0;
        wz[a] = a < sz.count ? delta_weight(kind, sz.first + a - p.z) : 0.0;
    }
    const Index n_slice = static_cast<Index>(g.nx) * g.ny;
    for (int c = 0; c < sz.count; ++c) {
        const int k = g.local_slice(sz.first + c);
        if (k < 0)
            continue;
        for (int b = 0; b < sy.count; ++b) {
            const int j = sy.first + b;
            if (j < 0 || j >= g.ny)
                continue;
            for (int a = 0; a < sx.count; ++a) {
                int i = sx.first + a;
                if (g.periodic_x)
                    i = wrap(i, g.nx);
                else if (i < 0 || i >= g.nx)
                    continue;
                visit(static_cast<Index>(k) * n_slice + static_cast<Index>(j) * g.nx + i,
                      wx[a] * wy[b] * wz[c]);
            }
        }
    }
}

/// Cells of the widest stencil's box (4 x 4 x 4), the range of stencil_point's index.
inline constexpr int stencil_points = 64;

/// The point-th cell of the node's stencil box (x fastest, then y, then z): false where
/// the stencil is narrower than 4 or the cell lies outside the box or on another rank.
/// The cells and weights of for_stencil, one at a time, for work split over threads.
CAPFLOW_HD inline bool stencil_point(DeltaKind kind, const LatticeGrid& g, const Vec3& p, int point,
                                     Index& cell, double& weight)
{
    const int a = point % 4, b = (point / 4) % 4, c = point / 16;
    const DeltaStencil sx = delta_stencil(kind, p.x), sy = delta_stencil(kind, p.y),
                       sz = delta_stencil(kind, p.z);
    if (a >= sx.count || b >= sy.count || c >= sz.count)
        return false;
    const int k = g.local_slice(sz.first + c);
    const int j = sy.first + b;
    if (k < 0 || j < 0 || j >= g.ny)
        return false;
    int i = sx.first + a;
    if (g.periodic_x)
        i = wrap(i, g.nx);
    else if (i < 0 || i >= g.nx)
        return false;
    cell = static_cast<Index>(k) * g.nx * g.ny + static_cast<Index>(j) * g.nx + i;
    weight = delta_weight(kind, sx.first + a - p.x) * delta_weight(kind, sy.first + b - p.y) *
             delta_weight(kind, sz.first + c - p.z);
    return true;
}

} // namespace capflow::ibm
