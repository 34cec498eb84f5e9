#pragma once
/// Pull streaming with wall rules, lattice units, shifted populations.
///
/// Layout: structure of arrays, population q of cell c at f[q * n_stored + c], cells
/// numbered x fastest, then y, then z: every cell of the box, or (sparse storage) per row
/// only the run from its first to its last fluid node (LatticeView::row_start). The
/// buffer holds post-collision values f*(t-1);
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
#include "capflow/lbm/kernels/population_access.hpp"
#include "capflow/lbm/kernels/population_format.hpp"

#include <bit>
#include <cstdint>
#include <type_traits>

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

/// Which cells hold populations: every cell of the box (the solid 21 % of the paper's tube
/// included), or per row of the cross-section only the run from its first to its last
/// fluid node (sparse), the rows one after the other and the slices one after the other.
/// In the sparse storage a thread runs per stored cell (CellLaunch does not apply), no
/// sector is shared with a solid cell outside the runs, and a population moves exactly
/// its own bytes; the in-plane neighbours come from a table of the rows' starts
/// (LatticeView::row_start). Both give the same populations bitwise.
enum class PopulationStorage { box, sparse };

/// Populations per 32-byte sector, the unit in which a GPU's L2 cache writes to its memory:
/// a sector that a kernel writes only in part is read from memory before it is written
/// back (its ECC covers the whole sector), so a partial write costs a sector's read.
template <class Stored>
inline constexpr std::uint32_t sector_populations = 32 / sizeof(Stored);

/// Non-owning view of the lattice's static data, captured by value in kernels.
template <class Real>
struct LatticeView {
    LatticeShape shape;
    Index n_stored = 0;                 ///< cells that hold populations: the populations' stride
    const std::uint8_t* kind = nullptr; ///< per slice node: 0 solid, 1 bulk, 2 boundary
    const std::uint32_t* link_mask = nullptr;           ///< per slice node
    const std::int32_t* link_offset = nullptr;          ///< per slice node
    const Real* link_fraction = nullptr;                ///< per link
    const Real* link_wall_term = nullptr;               ///< per link: 6 w_q c_q.u_w
    WallRuleKind wall_rule = WallRuleKind::bounce_back; ///< read only by RuntimeWallRule
    /// Added to every population a pull reads: w_q delta of a density shift that the
    /// stored populations do not hold yet (rest, axis, diagonal weights; Lattice).
    Real population_shift[3] = {0, 0, 0};
    /// The wall pass (wall_link_incoming): per link of a slice, its node and its velocity
    /// packed as q | (cx + 1) << 5 | (cy + 1) << 7 | (cz + 1) << 9; per link of the box,
    /// slice after slice, what the link brings in at this step.
    Index links_per_slice = 0;
    const std::uint32_t* link_node = nullptr;
    const std::uint32_t* link_velocity = nullptr;
    const Real* wall_incoming = nullptr;
    /// The sectors that solid cells fill (StreamCollideCell): per slice node, bit p set
    /// where the node is solid and shares its sector with a fluid node when the slice's
    /// first cell lies p populations past a sector's start; p = (q cells_phase + z
    /// slice_phase) mod sector_populations for population q of slice z, the two phases
    /// being n_cells and n_slice modulo sector_populations (the arrays start on a sector).
    const std::uint16_t* sector_fill = nullptr;
    std::uint32_t cells_phase = 0, slice_phase = 0;
    /// The sparse storage (null: the box): per row y, at y + 1 (rows -1 and ny padded),
    /// the stored cell that x = 0 of the row would be, so that node (x, y) of a run is cell
    /// row_start[y + 1] + x of its slice; stored_per_slice cells a slice.
    const std::int32_t* row_start = nullptr;
    Index stored_per_slice = 0;
    CAPFLOW_HD Real shift(int q) const { return population_shift[q == 0 ? 0 : q <= 6 ? 1 : 2]; }
    /// Cells a slice holds: its stride in z.
    CAPFLOW_HD Index slice_stride() const
    {
        return row_start != nullptr ? stored_per_slice : shape.n_slice();
    }
    /// The stored cell of slice z's node (x, y), which must be held (a fluid node).
    CAPFLOW_HD Index stored_cell(Index x, Index y, Index z) const
    {
        if (row_start == nullptr)
            return x + shape.nx * y + shape.n_slice() * z;
        return static_cast<Index>(row_start[y + 1]) + x + stored_per_slice * z;
    }
};

/// A wall rule returns the population a cut link q brings in from `reflected` =
/// f*_qbar(x) (read in place of the cut link's source) and two values it asks for only
/// where it needs them: neighbour() = f*_qbar(x + c_q), the value the pull brings in
/// along qbar where qbar is not cut, and own() = f*_q(x).
struct BounceBackWall {
    template <class Real, class Neighbour, class Own>
    CAPFLOW_HD static Real incoming(std::uint32_t, int, Real, Real wall_term, Real reflected,
                                    const Neighbour&, const Own&)
    {
        return reflected + wall_term;
    }
};

struct BouzidiWall {
    template <class Real, class Neighbour, class Own>
    CAPFLOW_HD static Real incoming(std::uint32_t mask, int q, Real s, Real wall_term,
                                    Real reflected, const Neighbour& neighbour, const Own& own)
    {
        // f*_q(x) is read whichever branch is taken (a valid address for every cut link),
        // so that its load need not wait for s; neighbour() is read only where x + c_q is
        // inside the channel (in the wall pass it is a load, outside the store there).
        const Real self = own();
        if (s < Real(0.5)) {
            if ((mask >> opposite(q)) & 1u) // x + c_q is outside the channel too
                return reflected + wall_term;
            return Real(2) * s * reflected + (Real(1) - Real(2) * s) * neighbour() + wall_term;
        }
        const Real inverse = Real(1) / (Real(2) * s);
        return inverse * (reflected + (Real(2) * s - Real(1)) * self + wall_term);
    }
};

/// The rule chosen per call from view.wall_rule: part of the "every option" kernel.
struct RuntimeWallRule {
    template <class Real, class Neighbour, class Own>
    CAPFLOW_HD static Real incoming(WallRuleKind rule, std::uint32_t mask, int q, Real s,
                                    Real wall_term, Real reflected, const Neighbour& neighbour,
                                    const Own& own)
    {
        if (rule == WallRuleKind::bouzidi)
            return BouzidiWall::incoming(mask, q, s, wall_term, reflected, neighbour, own);
        return BounceBackWall::incoming(mask, q, s, wall_term, reflected, neighbour, own);
    }
};

/// Calls the rule, passing the view's rule kind to the run-time one.
template <class WallRule, class Real, class Neighbour, class Own>
CAPFLOW_HD inline Real wall_rule_incoming(const LatticeView<Real>& v, std::uint32_t mask, int q,
                                          Real s, Real wall_term, Real reflected,
                                          const Neighbour& neighbour, const Own& own)
{
    if constexpr (std::is_same_v<WallRule, RuntimeWallRule>)
        return WallRule::incoming(v.wall_rule, mask, q, s, wall_term, reflected, neighbour, own);
    else
        return WallRule::incoming(mask, q, s, wall_term, reflected, neighbour, own);
}

/// A cell's coordinates in the box and its node in the slice tables.
struct CellPlace {
    Index x, y, z, slice_node;
};

/// NodeLinks::mask of a solid node (no fluid link is ever bit 31).
inline constexpr std::uint32_t solid_node = std::uint32_t{1} << 31;

/// What a pull needs of its cell's node before it can address the populations: the cut
/// links (bit q set where x - c_q lies outside the channel; 0 in the bulk, solid_node for
/// a solid node) and the steps in stored cells to the same x in the rows y - 1 and y + 1.
struct NodeLinks {
    std::uint32_t mask;
    std::int32_t row_below, row_above;
};

/// A stored cell of a slice in the sparse storage: its place (x | y << 16) and its node's
/// cut links (NodeLinks::mask), 8 bytes read in one load. The box's tables give the mask
/// only after the kind, and the place only from the thread's list: a chain of three
/// dependent reads, each an L2 round trip once the populations streaming through L1 have
/// evicted the tables, before the first population load can issue. With the record the
/// chain is the record (L2) and the row starts (ny + 2 entries, read by every thread of a
/// slice: in L1). A 16-byte record with the row steps in it as well measured slower on a
/// large section (docs/performance.md, twenty-sixth session): its table took L2 room from
/// the populations.
struct alignas(8) StoredNode {
    std::uint32_t place, mask;
};

/// The links of node p with its mask known: the row steps from the view.
template <class Real>
CAPFLOW_HD inline NodeLinks node_links(const LatticeView<Real>& v, const CellPlace& p,
                                       std::uint32_t mask)
{
    if (v.row_start == nullptr)
        return {mask, -static_cast<std::int32_t>(v.shape.nx),
                static_cast<std::int32_t>(v.shape.nx)};
    const std::int32_t* row = v.row_start + p.y + 1;
    return {mask, row[-1] - row[0], row[1] - row[0]};
}

/// The links of node p from the view's slice tables.
template <class Real>
CAPFLOW_HD inline NodeLinks node_links(const LatticeView<Real>& v, const CellPlace& p)
{
    const std::uint8_t kind = v.kind[p.slice_node];
    return node_links(v, p,
                      kind == 0   ? solid_node
                      : kind == 2 ? v.link_mask[p.slice_node]
                                  : std::uint32_t{0});
}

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

/// The cells x + d of one stored cell x, for d of unit components, wrapped at the periodic
/// ends.
///
/// Cell indices in 32 bits (a rank's lattice holds fewer than 2^32 cells: Lattice checks),
/// added modulo 2^32: an index is in range once its wrap is added, and a 32-bit index into
/// a population's array is one multiply-add on the GPU. A step in y moves by nx in the
/// box and by the difference of two rows' starts in the sparse storage (NodeLinks); an
/// x + d that is held lies in its row's run, so its cell is that row's start plus its x.
/// In x a sparse row of a periodic channel is whole (Lattice), so the box's wrap applies.
struct Neighbourhood {
    using Cell32 = std::uint32_t;
    Cell32 here, nx, row_below, row_above, n_slice, x_low, x_high, z_low, z_high;

    template <class Real>
    CAPFLOW_HD Neighbourhood(const LatticeView<Real>& v, Index cell, const CellPlace& p,
                             const NodeLinks& links)
        : here(static_cast<Cell32>(cell)), nx(static_cast<Cell32>(v.shape.nx)),
          row_below(static_cast<Cell32>(links.row_below)),
          row_above(static_cast<Cell32>(links.row_above)),
          n_slice(static_cast<Cell32>(v.slice_stride()))
    {
        const LatticeShape& s = v.shape;
        // Added to x + d where it leaves the box through a periodic end: x for plates
        // only, z always, at the ring's ends and at the box's (the ghost slices of a rank
        // are never updated, but the moments of a whole box are taken).
        const auto n_box = static_cast<Cell32>(v.n_stored);
        x_low = s.periodic_x && p.x == 0 ? nx : 0;
        x_high = s.periodic_x && p.x == s.nx - 1 ? Cell32(0) - nx : 0;
        const auto ring_first = static_cast<Cell32>(s.ring_first);
        const auto ring_slices = static_cast<Cell32>(s.ring_count > 0 ? s.ring_count : s.nz);
        const Cell32 ring = ring_slices * n_slice, z = static_cast<Cell32>(p.z);
        z_low = z == ring_first ? ring : z == 0 ? n_box : 0;
        z_high = z == ring_first + ring_slices - 1    ? Cell32(0) - ring
                 : z == static_cast<Cell32>(s.nz) - 1 ? Cell32(0) - n_box
                                                      : 0;
    }
    CAPFLOW_HD Cell32 shifted(int dx, int dy, int dz) const
    {
        const Cell32 wrap = (dx < 0   ? x_low
                             : dx > 0 ? x_high
                                      : 0) +
                            (dz < 0   ? z_low
                             : dz > 0 ? z_high
                                      : 0);
        const Cell32 row = dy < 0 ? row_below : dy > 0 ? row_above : 0;
        return here + Cell32(dx) + row + n_slice * Cell32(dz) + wrap;
    }
};

/// Set bits of v (the cut links of a node below a velocity).
CAPFLOW_HD inline int count_bits(std::uint32_t v)
{
#if defined(__CUDA_ARCH__)
    return __popc(v);
#else
    return std::popcount(v);
#endif
}

/// Gathers the 19 pre-collision populations of a fluid cell at place p.
///
/// One path for every cell: each population is first read from its source cell x - c_q
/// (a fixed offset, plus a wrap where x - c_q crosses a periodic end of the box), a cut
/// link reading instead the value every wall rule starts from, f*_qbar(x) (the cell's
/// own, a valid address); then only the cut links of a boundary cell take the wall
/// rule, from the values in hand. A warp that holds a boundary cell (on the paper's
/// 80 x 80 cross-section most do: every row of the tube has two) so issues its 18 loads
/// together, as a warp of bulk cells does, and then diverges for the rules' arithmetic,
/// the links' tables and Bouzidi's load of f*_q(x) (BouzidiWall).
/// `hint`: the populations' cache hint (population_access.hpp).
template <class WallRule, CacheHint hint = CacheHint::keep, class Real, class Stored>
CAPFLOW_HD inline void pull(const Stored* f, const LatticeView<Real>& v, Index cell,
                            const CellPlace& p, const NodeLinks& links, Real (&g)[n_velocities])
{
    const Index n = v.n_stored;
    const Neighbourhood at(v, cell, p, links);
    const std::uint32_t mask = links.mask;
    // Read before the populations, so that the links' tables are not a round trip after
    // them.
    std::int32_t link = mask != 0 ? v.link_offset[p.slice_node] : 0;
    // The pending density shift is added to each value as it is read, before any wall
    // rule: the same operations, in the same order, as on populations that hold it.
    g[0] = population_value<Real>(load_population<hint>(f + at.here)) + v.shift(0);
    CAPFLOW_UNROLL
    for (int q = 1; q < n_velocities; ++q) {
        // One load from an address the link chooses, not a choice between two loads' values:
        // for that nvcc issued both loads for some q (the TRT unit's PTX: 960 16-bit loads
        // against 672), and on an H200 the choice of values cost the paper's-lattice kernel
        // 2.5 % in fp32 and 10 % in fp16s (docs/performance.md, twenty-eighth session).
        const bool cut = (mask >> q) & 1u;
        const Stored* source =
            cut ? f + opposite(q) * n + at.here : f + q * n + at.shifted(-cx(q), -cy(q), -cz(q));
        g[q] = population_value<Real>(load_population<hint>(source)) + v.shift(q);
    }
    if (mask == 0)
        return;
    CAPFLOW_UNROLL
    for (int q = 1; q < n_velocities; ++q) {
        if ((mask >> q) & 1u) {
            // g[q] is overwritten only here, and only cut links are: a rule reads the
            // uncut entries of g, which keep their pulled values.
            const int qb = opposite(q);
            g[q] = wall_rule_incoming<WallRule>(
                v, mask, q, v.link_fraction[link], v.link_wall_term[link], g[q],
                [&] { return g[qb]; },
                [&] {
                    return population_value<Real>(load_population<hint>(f + q * n + cell)) +
                           v.shift(q);
                });
            ++link;
        }
    }
}

/// The same, the node's links read from the view's tables.
template <class WallRule, class Real, class Stored>
CAPFLOW_HD inline void pull(const Stored* f, const LatticeView<Real>& v, Index cell,
                            const CellPlace& p, Real (&g)[n_velocities])
{
    pull<WallRule>(f, v, cell, p, node_links(v, p), g);
}

/// The same, locating the cell itself (the box storage, where a cell's index is its place).
template <class WallRule, class Real, class Stored>
CAPFLOW_HD inline void pull(const Stored* f, const LatticeView<Real>& v, Index cell,
                            Real (&g)[n_velocities])
{
    pull<WallRule>(f, v, cell, locate(v.shape, cell), g);
}

/// What cut link `link` (of its slice) of slice z brings in: the wall rule from the
/// values the pull would have in hand, read from the same addresses with the same shift,
/// so the result is the pull's bitwise. One thread a link, before the fused step: the
/// wall pass (WallStage::separate).
template <class WallRule, class Real, class Stored>
CAPFLOW_HD inline Real wall_link_incoming(const Stored* f, const LatticeView<Real>& v, Index z,
                                          Index link)
{
    const Index n = v.n_stored, node = v.link_node[link];
    const std::uint32_t velocity = v.link_velocity[link];
    const int q = static_cast<int>(velocity & 31u), qb = opposite(q);
    const int dx = static_cast<int>((velocity >> 5) & 3u) - 1;
    const int dy = static_cast<int>((velocity >> 7) & 3u) - 1;
    const int dz = static_cast<int>((velocity >> 9) & 3u) - 1;
    const auto nx = static_cast<std::uint32_t>(v.shape.nx),
               node32 = static_cast<std::uint32_t>(node);
    const std::uint32_t y = node32 / nx, x = node32 - y * nx;
    const Index cell = v.stored_cell(x, y, z);
    const CellPlace place{x, y, z, node};
    const Neighbourhood at(v, cell, place, node_links(v, place));
    const Real reflected = population_value<Real>(f[qb * n + cell]) + v.shift(qb);
    return wall_rule_incoming<WallRule>(
        v, v.link_mask[node], q, v.link_fraction[link], v.link_wall_term[link], reflected,
        [&] { return population_value<Real>(f[qb * n + at.shifted(dx, dy, dz)]) + v.shift(qb); },
        [&] { return population_value<Real>(f[q * n + cell]) + v.shift(q); });
}

/// The pull of the fused step after the wall pass: a cut link reads what the pass left
/// for it instead of f*_qbar(x), and no rule runs here. Every lane of a warp issues the
/// same 18 loads and none diverges: the rules' branches, tables and extra loads are all
/// in the pass, which runs over the cut links alone.
template <CacheHint hint = CacheHint::keep, class Real, class Stored>
CAPFLOW_HD inline void pull_after_wall_pass(const Stored* f, const LatticeView<Real>& v, Index cell,
                                            const CellPlace& p, const NodeLinks& links,
                                            Real (&g)[n_velocities])
{
    const Index n = v.n_stored;
    const Neighbourhood at(v, cell, p, links);
    const std::uint32_t mask = links.mask;
    const bool boundary = mask != 0;
    // The node's first link in the box: slice after slice, nodes in order within one.
    const auto first_link =
        boundary ? static_cast<std::uint32_t>(p.z * v.links_per_slice + v.link_offset[p.slice_node])
                 : std::uint32_t{0};
    g[0] = population_value<Real>(load_population<hint>(f + at.here)) + v.shift(0);
    CAPFLOW_UNROLL
    for (int q = 1; q < n_velocities; ++q) {
        const bool cut = (mask >> q) & 1u;
        const std::uint32_t below = mask & ((std::uint32_t{1} << q) - 1u);
        g[q] = cut ? v.wall_incoming[first_link + count_bits(below)]
                   : population_value<Real>(
                         load_population<hint>(f + q * n + at.shifted(-cx(q), -cy(q), -cz(q)))) +
                         v.shift(q);
    }
}

/// The same, the node's links read from the view's tables.
template <class Real, class Stored>
CAPFLOW_HD inline void pull_after_wall_pass(const Stored* f, const LatticeView<Real>& v, Index cell,
                                            const CellPlace& p, Real (&g)[n_velocities])
{
    pull_after_wall_pass(f, v, cell, p, node_links(v, p), g);
}

} // namespace capflow::lbm
