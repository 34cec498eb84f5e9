#pragma once
/// Pull streaming with wall rules, lattice units, shifted populations.
///
/// Layout: structure of arrays, population q of cell c at f[q * n_cells + c], cells
/// numbered x fastest, then y, then z. The buffer holds post-collision values f*(t-1);
/// the pull gathers f_q(x, t) = f*_q(x - c_q, t - 1), or for a cut link (x - c_q
/// outside the channel) the value the wall rule returns:
///   half-way bounce-back (Ladd 1994, moving wall):  f_q = f*_qbar(x) + 6 w_q c_q.u_w
///   Bouzidi, Firdaouss & Lallemand 2001 (doi:10.1063/1.1399290), wall at fraction s:
///     s <  1/2:  f_q = 2s f*_qbar(x) + (1 - 2s) f*_qbar(x + c_q) + 6 w_q c_q.u_w
///     s >= 1/2:  f_q = [f*_qbar(x) + (2s - 1) f*_q(x) + 6 w_q c_q.u_w] / (2s)
///   (moving-wall term after Lallemand & Luo 2003, doi:10.1016/S0021-9991(03)00233-8);
///   where x + c_q is itself cut off (a gap under two cells) s < 1/2 falls back to
///   bounce-back. The wall density in the moving-wall term is taken as rho0 = 1.

#include "capflow/core/config.hpp"
#include "capflow/lbm/d3q19.hpp"

#include <cstdint>

namespace capflow::lbm {

/// The box and its periodicity; z is always periodic.
struct LatticeShape {
    Index nx = 1, ny = 1, nz = 1;
    bool periodic_x = false;
    CAPFLOW_HD Index n_slice() const { return nx * ny; }
    CAPFLOW_HD Index n_cells() const { return nx * ny * nz; }
};

enum class WallRuleKind : int { bounce_back = 0, bouzidi = 1 };

/// Non-owning view of the lattice's static data, captured by value in kernels.
template <class Real>
struct LatticeView {
    LatticeShape shape;
    Index n_cells = 0;
    const std::uint8_t* kind = nullptr;        ///< per slice node: 0 solid, 1 bulk, 2 boundary
    const std::uint32_t* link_mask = nullptr;  ///< per slice node
    const std::int32_t* link_offset = nullptr; ///< per slice node
    const Real* link_fraction = nullptr;       ///< per link
    const Real* link_wall_term = nullptr;      ///< per link: 6 w_q c_q.u_w
    WallRuleKind wall_rule = WallRuleKind::bounce_back; ///< read only by RuntimeWallRule
};

/// Index of the cell at (x + dx, y + dy, z + dz) with periodic wrap; valid for the
/// links that are not cut (the mask guarantees the target exists).
CAPFLOW_HD inline Index neighbour(const LatticeShape& s, Index x, Index y, Index z, int dx, int dy,
                                  int dz)
{
    Index xn = x + dx, yn = y + dy, zn = z + dz;
    xn += (xn < 0) ? s.nx : 0;
    xn -= (xn >= s.nx) ? s.nx : 0;
    yn += (yn < 0) ? s.ny : 0;
    yn -= (yn >= s.ny) ? s.ny : 0;
    zn += (zn < 0) ? s.nz : 0;
    zn -= (zn >= s.nz) ? s.nz : 0;
    return xn + s.nx * (yn + s.ny * zn);
}

struct BounceBackWall {
    template <class Real>
    CAPFLOW_HD static Real incoming(const Real* f, const LatticeView<Real>&, Index n, Index cell,
                                    Index, std::uint32_t, int q, Real, Real wall_term)
    {
        return f[opposite(q) * n + cell] + wall_term;
    }
};

struct BouzidiWall {
    template <class Real>
    CAPFLOW_HD static Real incoming(const Real* f, const LatticeView<Real>&, Index n, Index cell,
                                    Index forward, std::uint32_t mask, int q, Real s,
                                    Real wall_term)
    {
        const int qb = opposite(q);
        const Real reflected = f[qb * n + cell];
        if (s < Real(0.5)) {
            if ((mask >> qb) & 1u) // x + c_q is outside the channel too
                return reflected + wall_term;
            return Real(2) * s * reflected + (Real(1) - Real(2) * s) * f[qb * n + forward] +
                   wall_term;
        }
        const Real inverse = Real(1) / (Real(2) * s);
        return inverse * (reflected + (Real(2) * s - Real(1)) * f[q * n + cell] + wall_term);
    }
};

/// The rule chosen per call from view.wall_rule: part of the "every option" kernel.
struct RuntimeWallRule {
    template <class Real>
    CAPFLOW_HD static Real incoming(const Real* f, const LatticeView<Real>& v, Index n, Index cell,
                                    Index forward, std::uint32_t mask, int q, Real s,
                                    Real wall_term)
    {
        if (v.wall_rule == WallRuleKind::bouzidi)
            return BouzidiWall::incoming(f, v, n, cell, forward, mask, q, s, wall_term);
        return BounceBackWall::incoming(f, v, n, cell, forward, mask, q, s, wall_term);
    }
};

/// A cell's coordinates in the box and its node in the slice tables.
struct CellPlace {
    Index x, y, z, slice_node;
};

/// The place of a cell, from two 32-bit divisions: the GPU emulates 64-bit integer
/// division in ~100 instructions, 32-bit in ~20, and the fused kernel needs this for
/// every cell (a rank's lattice holds fewer than 2^32 cells: Lattice checks).
CAPFLOW_HD inline CellPlace locate(const LatticeShape& s, Index cell)
{
    const auto c = static_cast<std::uint32_t>(cell);
    const auto nx = static_cast<std::uint32_t>(s.nx), ny = static_cast<std::uint32_t>(s.ny);
    const std::uint32_t row = c / nx, z = row / ny;
    const std::uint32_t x = c - row * nx, y = row - z * ny;
    return {x, y, z, x + static_cast<Index>(nx) * y};
}

/// Gathers the 19 pre-collision populations of a fluid cell at place p.
template <class WallRule, class Real>
CAPFLOW_HD inline void pull(const Real* f, const LatticeView<Real>& v, Index cell,
                            const CellPlace& p, Real (&g)[n_velocities])
{
    const LatticeShape& s = v.shape;
    const Index n = v.n_cells;
    const Index x = p.x, y = p.y, z = p.z, slice_node = p.slice_node;
    const bool boundary = v.kind[slice_node] == 2;
    g[0] = f[cell];
    if (!boundary && x > 0 && x < s.nx - 1 && y > 0 && y < s.ny - 1 && z > 0 && z < s.nz - 1) {
        // Bulk cell away from every edge of the box: each neighbour is a fixed offset
        // away, no wrap (the same values as below, fewer integer operations).
        CAPFLOW_UNROLL
        for (int q = 1; q < n_velocities; ++q)
            g[q] = f[q * n + cell - (cx(q) + s.nx * (cy(q) + s.ny * cz(q)))];
        return;
    }
    const std::uint32_t mask = boundary ? v.link_mask[slice_node] : 0u;
    std::int32_t link = boundary ? v.link_offset[slice_node] : 0;
    CAPFLOW_UNROLL
    for (int q = 1; q < n_velocities; ++q) {
        if ((mask >> q) & 1u) {
            const Index forward =
                (mask >> opposite(q)) & 1u ? cell : neighbour(s, x, y, z, cx(q), cy(q), cz(q));
            g[q] = WallRule::incoming(f, v, n, cell, forward, mask, q, v.link_fraction[link],
                                      v.link_wall_term[link]);
            ++link;
        } else {
            g[q] = f[q * n + neighbour(s, x, y, z, -cx(q), -cy(q), -cz(q))];
        }
    }
}

/// The same, locating the cell itself.
template <class WallRule, class Real>
CAPFLOW_HD inline void pull(const Real* f, const LatticeView<Real>& v, Index cell,
                            Real (&g)[n_velocities])
{
    pull<WallRule>(f, v, cell, locate(v.shape, cell), g);
}

} // namespace capflow::lbm
