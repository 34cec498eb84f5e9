#pragma once
// Launch of the fused kernel for one combination; included by the translation
// units that instantiate the combinations (one per collision operator, so that
// the build compiles them in parallel).

#include "capflow/core/launch.hpp"
#include "capflow/lbm/fluid_kernels.hpp"
#include "capflow/lbm/kernels/stream_collide.hpp"

#include <type_traits>

namespace capflow::lbm::detail {

/// The fused kernel's block shape: threads a block and blocks a multiprocessor, so that
/// a later change that needs more registers shows in ptxas as spills instead of silently
/// losing a block. Registers cap at 65,536 / (threads x blocks) (ptxas, sm_90):
/// - fp32, wall rules in the pull: 256 x 4 (at most 64; BGK, TRT and MRT use 62-64,
///   32 warps resident, 18 loads each in flight). 128 x 9 (56) spills up to 20 bytes in
///   MRT.
/// - fp64, rules in the pull: 128 x 5 (at most 96; they use 90-96, no spills; 20 warps
///   resident), between 256 x 2 (92-124 registers, 16 warps) and 256 x 3 (80), which
///   spills 40-76 bytes.
/// - after the wall pass the pull holds no rule: 256 x 5 in fp32 (48 registers), 256 x 3
///   in fp64 (78-80); a few kernels spill 4-12 bytes to L1.
/// - fp16s populations (fp32 arithmetic): 256 x 5 (48 registers) with the rules in the
///   pull too. It spills 4-28 bytes as 256 x 4 does (64), and its 40 warps keep more of
///   the half-size loads in flight: on an H200 +12 % on the paper's tube and +13 % on a
///   320 x 320 x 640 one (sparse storage) over 256 x 4; 256 x 6 (40 registers, spills up
///   to 142 bytes) is faster in the large box only. The same shape for fp32 gains 2.7 %
///   on the paper's sparse tube and loses 4-7 % elsewhere (docs/performance.md,
///   twenty-seventh session).
/// MRT, one moment at a time in place, holds no more than the populations; the generic
/// kernel, which may run any operator, fits the same.
template <class Real, class WallRule, class Stored>
struct StreamCollideShape {
    static constexpr bool wall_pass = std::is_same_v<WallRule, AfterWallPass>;
    static constexpr bool fp64_rules = !wall_pass && sizeof(Real) == sizeof(double);
    static constexpr bool fp16s = std::is_same_v<Stored, Fp16s>;
    static constexpr int block_threads = fp64_rules ? 128 : 256;
    static constexpr int min_blocks =
        fp64_rules ? 5
        : fp16s    ? 5
                   : (sizeof(Real) == sizeof(float) ? 4 : 2) + (wall_pass ? 1 : 0);
};

template <class Real, class WallRule, class Stored, class F>
void for_each_cell(Index n, F f)
{
    using Shape = StreamCollideShape<Real, WallRule, Stored>;
    for_each<Shape::min_blocks, Shape::block_threads>(n, f);
}

/// Launches `cell` over the slices first_slice .. + n_slices - 1: in the sparse storage
/// one thread per stored cell; in the box one per cell (in rows or in tiles) or per fluid
/// cell (and solid cell that fills a sector) as the lattice asks.
template <class Real, class WallRule, class Cell>
void launch_cells(const Lattice<Real>& lattice, const Cell& cell, Index first_slice, Index n_slices)
{
    using Stored = std::remove_pointer_t<decltype(Cell::f_out)>;
    const Index n_slice = lattice.shape().n_slice(), nx = lattice.shape().nx;
    if (lattice.storage() == PopulationStorage::sparse) {
        // Slice s of the range, the j-th stored cell of the slice: its record (the same in
        // every slice) gives its place and its cut links in one load.
        const StoredNode* nodes = lattice.stored_slice_nodes();
        const auto n_listed = static_cast<std::uint32_t>(lattice.stored_per_slice());
        for_each_cell<Real, WallRule, Stored>(n_slices * n_listed, [=] CAPFLOW_LAMBDA(Index i) {
            const auto j = static_cast<std::uint32_t>(i);
            const std::uint32_t s = j / n_listed, listed = j - s * n_listed;
            const StoredNode node = nodes[listed];
            const Index x = node.place & 0xffffu, y = node.place >> 16, z = first_slice + s;
            const CellPlace place{x, y, z, x + nx * y};
            cell.at(listed + n_listed * z, place, node_links(cell.lattice, place, node.mask));
        });
        return;
    }
    if (lattice.cell_launch() == CellLaunch::fluid_cells) {
        // The j-th node of the slice's list (the same in every slice), x and y packed.
        const std::uint32_t* nodes = lattice.launched_slice_nodes();
        const auto n_listed = static_cast<std::uint32_t>(lattice.n_launched_slice_nodes());
        for_each_cell<Real, WallRule, Stored>(n_slices * n_listed, [=] CAPFLOW_LAMBDA(Index i) {
            const auto j = static_cast<std::uint32_t>(i);
            const std::uint32_t s = j / n_listed, listed = j - s * n_listed;
            const std::uint32_t packed = nodes[listed];
            const Index x = packed & 0xffffu, y = packed >> 16, z = first_slice + s;
            const Index slice_node = x + nx * y;
            cell.at(slice_node + n_slice * z, CellPlace{x, y, z, slice_node});
        });
        return;
    }
    if (lattice.cell_launch() == CellLaunch::tiles_16x2 ||
        lattice.cell_launch() == CellLaunch::tiles_8x4) {
        // A warp a tile of tile_x x tile_y nodes, tiles in rows across the section; the
        // tiles overhanging the section's edge leave their outer lanes idle.
        const std::uint32_t tile_x = lattice.cell_launch() == CellLaunch::tiles_16x2 ? 16 : 8;
        const std::uint32_t tile_y = 32 / tile_x;
        const auto nx32 = static_cast<std::uint32_t>(nx);
        const auto ny = static_cast<std::uint32_t>(lattice.shape().ny);
        const std::uint32_t tiles_x = (nx32 + tile_x - 1) / tile_x;
        const std::uint32_t per_slice = 32 * tiles_x * ((ny + tile_y - 1) / tile_y);
        for_each_cell<Real, WallRule, Stored>(n_slices * per_slice, [=] CAPFLOW_LAMBDA(Index i) {
            const auto j = static_cast<std::uint32_t>(i);
            const std::uint32_t s = j / per_slice, in_slice = j - s * per_slice;
            const std::uint32_t tile = in_slice / 32, lane = in_slice % 32;
            const std::uint32_t tile_row = tile / tiles_x;
            const std::uint32_t x = (tile - tile_row * tiles_x) * tile_x + lane % tile_x;
            const std::uint32_t y = tile_row * tile_y + lane / tile_x;
            if (x >= nx32 || y >= ny)
                return;
            const Index slice_node = x + nx * y, z = first_slice + s;
            cell.at(slice_node + n_slice * z, CellPlace{x, y, z, slice_node});
        });
        return;
    }
    const Index first_cell = first_slice * n_slice;
    for_each_cell<Real, WallRule, Stored>(n_slices * n_slice,
                                          [=] CAPFLOW_LAMBDA(Index i) { cell(first_cell + i); });
}

template <class Real, class Collision, class WallRule, ForceField field, class Stored,
          CacheHint hint>
void launch_stream_collide_stored(Lattice<Real>& lattice, const StepInputs<Real>& in,
                                  Index first_slice, Index n_slices)
{
    const auto make = [&](auto rule) {
        return StreamCollideCell<Real, Collision, decltype(rule), field, Stored, hint>{
            lattice.template populations_as<Stored>(),
            lattice.template next_populations_as<Stored>(),
            lattice.view(in.wall_rule),
            in.rates,
            in.body_force[0],
            in.body_force[1],
            in.body_force[2],
            field == ForceField::per_cell ? lattice.force_field() : nullptr,
            in.rounding_step,
            in.rounding_z_offset};
    };
    // After the wall pass the kernel is the same for every rule: one instance of it.
    if (lattice.wall_stage() == WallStage::separate)
        launch_cells<Real, AfterWallPass>(lattice, make(AfterWallPass{}), first_slice, n_slices);
    else
        launch_cells<Real, WallRule>(lattice, make(WallRule{}), first_slice, n_slices);
}

template <class Real, class Collision, class WallRule, ForceField field,
          CacheHint hint = CacheHint::keep>
void launch_stream_collide(Lattice<Real>& lattice, const StepInputs<Real>& in, Index first_slice,
                           Index n_slices)
{
    if constexpr (std::is_same_v<Real, float>)
        if (lattice.format() == PopulationFormat::fp16s) {
            launch_stream_collide_stored<Real, Collision, WallRule, field, Fp16s, hint>(
                lattice, in, first_slice, n_slices);
            return;
        }
    // fp32 and fp64 populations take plain accesses whatever the hint (population_access.hpp).
    launch_stream_collide_stored<Real, Collision, WallRule, field, Real, CacheHint::keep>(
        lattice, in, first_slice, n_slices);
}

/// The kernel without the force field of one wall rule, with the populations' cache hint:
/// the streaming hint is built for fp32 arithmetic only, and taken by 16-bit populations
/// alone, where it was measured to shorten the capsule's step (fp32 populations: no gain
/// beside the chain, 15 % slower alone; fp64: 7 % slower).
template <class Real, class Collision, class WallRule>
StreamCollideFn<Real> select_unforced(CacheHint hint)
{
    if constexpr (std::is_same_v<Real, float>) {
        if (hint == CacheHint::evict_first)
            return &launch_stream_collide<Real, Collision, WallRule, ForceField::none,
                                          CacheHint::evict_first>;
    } else if (hint == CacheHint::evict_first) {
        throw Error("the populations' streaming hint is built for fp32 arithmetic only");
    }
    return &launch_stream_collide<Real, Collision, WallRule, ForceField::none>;
}

/// The kernel of one collision and wall rule; the streaming hint (evict_first) only for a
/// kernel without the force field (the slices that run beside the capsule's chain).
template <class Real, class Collision>
StreamCollideFn<Real> select_for_collision(WallRuleKind wall, bool with_force_field, CacheHint hint)
{
    if (wall == WallRuleKind::bouzidi)
        return with_force_field
                   ? &launch_stream_collide<Real, Collision, BouzidiWall, ForceField::per_cell>
                   : select_unforced<Real, Collision, BouzidiWall>(hint);
    return with_force_field
               ? &launch_stream_collide<Real, Collision, BounceBackWall, ForceField::per_cell>
               : select_unforced<Real, Collision, BounceBackWall>(hint);
}

template <class Real>
StreamCollideFn<Real> select_bgk(WallRuleKind wall, bool with_force_field, CacheHint hint);
template <class Real>
StreamCollideFn<Real> select_trt(WallRuleKind wall, bool with_force_field, CacheHint hint);
template <class Real>
StreamCollideFn<Real> select_mrt(WallRuleKind wall, bool with_force_field, CacheHint hint);
template <class Real>
StreamCollideFn<Real> select_generic();

} // namespace capflow::lbm::detail
