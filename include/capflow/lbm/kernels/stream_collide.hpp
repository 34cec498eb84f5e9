#pragma once
/// The fused pull-stream + collide kernel of one cell (lattice units).
///
/// Per fluid cell: pull the 19 populations (stream.hpp), add the per-cell force to
/// the uniform body force where the scene has a force field, collide (collision.hpp),
/// store into the other buffer at the same cell. Solid cells are never read through an
/// uncut link; they write only where they share a 32-byte sector with fluid cells. The
/// wall rules run in the pull (WallRule) or, before the step, in the wall pass (WallRule =
/// AfterWallPass). Bytes per fluid-cell update: 2 x 19 x sizeof(Stored) (+ the slice
/// tables, which stay in cache, + the cut links of boundary cells).

#include "capflow/lbm/kernels/collision.hpp"
#include "capflow/lbm/kernels/stream.hpp"

#include <type_traits>

namespace capflow::lbm {

enum class ForceField { none, per_cell };

/// The WallRule of a fused step that runs after the wall pass: its pull takes the cut
/// links' values from the pass (pull_after_wall_pass) and applies no rule itself.
struct AfterWallPass {};

/// Stored: the populations' type in memory (Real, or Fp16s: population_format.hpp); the
/// arithmetic is Real's. hint: the populations' cache hint (population_access.hpp).
template <class Real, class Collision, class WallRule, ForceField field, class Stored = Real,
          CacheHint hint = CacheHint::keep>
struct StreamCollideCell {
    const Stored* f_in;
    Stored* f_out;
    LatticeView<Real> lattice;
    CollisionRates<Real> rates;
    Real fx, fy, fz;
    const Real* force; ///< SoA force field (x, y, z), or null when field == none
    /// The stochastic rounding of fp16s (population_format.hpp): the step, and the global
    /// slice of local slice 0.
    std::uint32_t rounding_step;
    std::int64_t rounding_z_offset;

    /// A cell of the box (the box storage).
    CAPFLOW_HD void operator()(Index cell) const { at(cell, locate(lattice.shape, cell)); }

    /// Stored cell `cell` at a known place, its node's links read from the slice tables.
    CAPFLOW_HD void at(Index cell, const CellPlace& place) const
    {
        at(cell, place, node_links(lattice, place));
    }

    /// Stored cell `cell` at a known place with its node's links in hand: solid cells only
    /// fill the sectors they share with fluid cells.
    CAPFLOW_HD void at(Index cell, const CellPlace& place, const NodeLinks& links) const
    {
        if (links.mask == solid_node) {
            fill_shared_sectors(cell, place);
            return;
        }
        update(cell, place, links);
    }

    /// Writes the rest state (0: populations are shifted, g = f - w) into the populations
    /// of a solid cell whose sector also holds fluid cells, so that the step writes whole
    /// sectors only: a partial one would cost the card a read of it (sector_populations).
    /// Nothing reads a solid cell's populations (its links to fluid cells are cut), so
    /// the value is never used; 0 keeps checkpoints free of stale values.
    CAPFLOW_HD void fill_shared_sectors(Index cell, const CellPlace& place) const
    {
        const std::uint32_t fill = lattice.sector_fill[place.slice_node];
        if (fill == 0)
            return;
        constexpr std::uint32_t phase_mask = sector_populations<Stored> - 1;
        const Index n = lattice.n_stored;
        const auto here = static_cast<std::uint32_t>(cell);
        const std::uint32_t slice_phase = static_cast<std::uint32_t>(place.z) * lattice.slice_phase;
        CAPFLOW_UNROLL
        for (int q = 0; q < n_velocities; ++q) {
            const std::uint32_t phase =
                (static_cast<std::uint32_t>(q) * lattice.cells_phase + slice_phase) & phase_mask;
            if ((fill >> phase) & 1u)
                store_population<hint>(f_out + q * n + here, stored_population<Stored>(Real(0)));
        }
    }

    /// A fluid cell at a known place.
    CAPFLOW_HD void update(Index cell, const CellPlace& place, const NodeLinks& links) const
    {
        Real g[n_velocities];
        if constexpr (std::is_same_v<WallRule, AfterWallPass>)
            pull_after_wall_pass<hint>(f_in, lattice, cell, place, links, g);
        else
            pull<WallRule, hint>(f_in, lattice, cell, place, links, g);
        Real gx = fx, gy = fy, gz = fz;
        if constexpr (field == ForceField::per_cell) {
            // The force field covers the box, whatever the populations' storage.
            const Index n = lattice.shape.n_cells();
            const Index box = place.slice_node + lattice.shape.n_slice() * place.z;
            gx += force[box];
            gy += force[n + box];
            gz += force[2 * n + box];
        }
        Collision::apply(g, rates, gx, gy, gz);
        const Index n = lattice.n_stored;
        const auto here = static_cast<std::uint32_t>(cell); // as in pull()
        if constexpr (std::is_same_v<Stored, Fp16s>) {
            // The place in the whole channel, modulo 2^32 (only the bits' stream needs it).
            const auto slice = static_cast<std::uint32_t>(place.z + rounding_z_offset);
            RoundingBits bits(static_cast<std::uint32_t>(place.slice_node) +
                                  static_cast<std::uint32_t>(lattice.shape.n_slice()) * slice,
                              rounding_step);
            CAPFLOW_UNROLL
            for (int q = 0; q < n_velocities; ++q)
                store_population<hint>(f_out + q * n + here,
                                       stored_population<Stored>(g[q], bits.next()));
        } else {
            CAPFLOW_UNROLL
            for (int q = 0; q < n_velocities; ++q)
                store_population<hint>(f_out + q * n + here, g[q]);
        }
    }
};

} // namespace capflow::lbm
