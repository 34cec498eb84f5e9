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

/// The box and its periodicity; z is always periodic. A pull in z wraps at the ends
/// of the slices ring_first .. ring_first + ring_count - 1 (ring_count 0: the whole
/// box), and at the box's own ends outside them. One rank's slab is its own
/// neighbour across the channel's periodic ends: there the ring is the slab (slices
/// 1 .. nl), so the pull reads the far face directly and the ghosts are never copied.
struct LatticeShape {
    Index nx = 1, ny = 1, nz = 1;
    bool periodic_x = false;
    Index ring_first = 0, ring_count = 0;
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
    /// Added to every population a pull reads: w_q delta of a density shift that the
    /// stored populations do not hold yet (rest, axis, diagonal weights; Lattice).
    Real population_shift[3] = {0, 0, 0};
    CAPFLOW_HD Real shift(int q) const { return population_shift[q == 0 ? 0 : q <= 6 ? 1 : 2]; }
};

/// A wall rule returns the population a cut link q brings in, from what the pull has
/// already read: `reflected` = f*_qbar(x) (read in place of the cut link's source) and
/// g, whose uncut entries hold their pulled values (g[qbar] = f*_qbar(x + c_q) where
/// qbar is not cut). Only Bouzidi's s >= 1/2 branch reads one more value, f*_q(x).
struct BounceBackWall {
    template <class Real>
    CAPFLOW_HD static Real incoming(const Real*, const LatticeView<Real>&, Index, Index,
                                    std::uint32_t, int, Real, Real wall_term, Real reflected,
                                    const Real (&)[n_velocities])
    {
        return reflected + wall_term;
    }
};

struct BouzidiWall {
    template <class Real>
    CAPFLOW_HD static Real incoming(const Real* f, const LatticeView<Real>& v, Index n, Index cell,
                                    std::uint32_t mask, int q, Real s, Real wall_term,
                                    Real reflected, const Real (&g)[n_velocities])
    {
        const int qb = opposite(q);
        if (s < Real(0.5)) {
            if ((mask >> qb) & 1u) // x + c_q is outside the channel too
                return reflected + wall_term;
            return Real(2) * s * reflected + (Real(1) - Real(2) * s) * g[qb] + wall_term;
        }
        const Real inverse = Real(1) / (Real(2) * s);
        const Real own = f[q * n + cell] + v.shift(q);
        return inverse * (reflected + (Real(2) * s - Real(1)) * own + wall_term);
    }
};

/// The rule chosen per call from view.wall_rule: part of the "every option" kernel.
struct RuntimeWallRule {
    template <class Real>
    CAPFLOW_HD static Real incoming(const Real* f, const LatticeView<Real>& v, Index n, Index cell,
                                    std::uint32_t mask, int q, Real s, Real wall_term,
                                    Real reflected, const Real (&g)[n_velocities])
    {
        if (v.wall_rule == WallRuleKind::bouzidi)
            return BouzidiWall::incoming(f, v, n, cell, mask, q, s, wall_term, reflected, g);
        return BounceBackWall::incoming(f, v, n, cell, mask, q, s, wall_term, reflected, g);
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
///
/// One path for every cell: each population is first read from its source cell x - c_q
/// (a fixed offset, plus a wrap where x - c_q crosses a periodic end of the box), a cut
/// link reading instead the value every wall rule starts from, f*_qbar(x) (the cell's
/// own, a valid address); then only the cut links of a boundary cell take the wall
/// rule, from the values in hand. A warp that holds a boundary cell (on the paper's
/// 80 x 80 cross-section most do: every row of the tube has two) so issues its 18 loads
/// together, as a warp of bulk cells does, and then diverges only for arithmetic (and
/// Bouzidi's one load for a wall beyond the half-way point).
template <class WallRule, class Real>
CAPFLOW_HD inline void pull(const Real* f, const LatticeView<Real>& v, Index cell,
                            const CellPlace& p, Real (&g)[n_velocities])
{
    const LatticeShape& s = v.shape;
    const Index n = v.n_cells;
    // Cell indices in 32 bits (a rank's lattice holds fewer than 2^32 cells: Lattice
    // checks), added modulo 2^32: a source index is in range once its wrap is added, and
    // a 32-bit index into the population's array is one multiply-add on the GPU.
    using Cell32 = std::uint32_t;
    const auto nx = static_cast<Cell32>(s.nx), n_slice = static_cast<Cell32>(s.n_slice());
    const auto n_box = static_cast<Cell32>(s.n_cells()), here = static_cast<Cell32>(cell);
    // Added to x + d where it leaves the box through a periodic end: x for plates only,
    // z always, at the ring's ends and at the box's (the ghost slices of a rank are never
    // updated, but the moments of a whole box are taken).
    const Cell32 x_low = s.periodic_x && p.x == 0 ? nx : 0;
    const Cell32 x_high = s.periodic_x && p.x == s.nx - 1 ? Cell32(0) - nx : 0;
    const auto ring_first = static_cast<Cell32>(s.ring_first);
    const auto ring_slices = static_cast<Cell32>(s.ring_count > 0 ? s.ring_count : s.nz);
    const Cell32 ring = ring_slices * n_slice, z = static_cast<Cell32>(p.z);
    const Cell32 z_low = z == ring_first ? ring : z == 0 ? n_box : 0;
    const Cell32 z_high = z == ring_first + ring_slices - 1    ? Cell32(0) - ring
                          : z == static_cast<Cell32>(s.nz) - 1 ? Cell32(0) - n_box
                                                               : 0;
    const auto wrap = [&](int dx, int dz) {
        return (dx < 0 ? x_low : dx > 0 ? x_high : 0) + (dz < 0 ? z_low : dz > 0 ? z_high : 0);
    };
    // x + d for d = (dx, dy, dz) of unit components, wrapped.
    const auto shifted = [&](int dx, int dy, int dz) {
        return here + Cell32(dx) + nx * Cell32(dy) + n_slice * Cell32(dz) + wrap(dx, dz);
    };
    const std::uint32_t mask =
        v.kind[p.slice_node] == 2 ? v.link_mask[p.slice_node] : std::uint32_t{0};
    // The pending density shift is added to each value as it is read, before any wall
    // rule: the same operations, in the same order, as on populations that hold it.
    g[0] = f[here] + v.shift(0);
    CAPFLOW_UNROLL
    for (int q = 1; q < n_velocities; ++q) {
        const bool cut = (mask >> q) & 1u;
        g[q] = (cut ? (f + opposite(q) * n)[here] : (f + q * n)[shifted(-cx(q), -cy(q), -cz(q))]) +
               v.shift(q);
    }
    if (mask == 0)
        return;
    std::int32_t link = v.link_offset[p.slice_node];
    CAPFLOW_UNROLL
    for (int q = 1; q < n_velocities; ++q) {
        if ((mask >> q) & 1u) {
            // g[q] is overwritten only here, and only cut links are: a rule reads the
            // uncut entries of g, which keep their pulled values.
            g[q] = WallRule::incoming(f, v, n, cell, mask, q, v.link_fraction[link],
                                      v.link_wall_term[link], g[q], g);
            ++link;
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
