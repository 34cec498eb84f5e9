// The populations' cache hint (kernels/population_access.hpp) changes where the GPU keeps
// their lines, never their values: the fused step with the streaming hint writes the same
// bits as without it, with Bouzidi's rule on cut links, in every storage and launch, for
// fp16s populations (the only ones that take it). On the CPU both are plain accesses; on
// the GPU (the carried tests) the hinted kernels are other instances with other loads and
// stores, and this is their check.
#include "capflow/lbm/fluid_kernels.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace capflow::lbm {
namespace {

// A disk of fluid in a 15 x 13 cross-section, 4 slices; odd sizes put a slice's start at a
// different place in its sector for every population.
constexpr Index nx = 15, ny = 13, nz = 4;

bool fluid_node(Index x, Index y)
{
    const double dx = static_cast<double>(x) - 7.0, dy = static_cast<double>(y) - 6.0;
    return dx * dx + dy * dy < 5.2 * 5.2;
}

/// The disk's cut links: link q of a fluid node is cut where its source x - c_q lies in
/// the solid, at wall fractions that differ from link to link (Bouzidi's two branches).
SliceBoundary disk_with_cut_links()
{
    SliceBoundary b;
    const auto n_slice = static_cast<std::size_t>(nx * ny);
    b.kind.assign(n_slice, 0);
    b.link_mask.assign(n_slice, 0);
    b.link_offset.assign(n_slice, 0);
    std::int32_t links = 0;
    for (Index y = 0; y < ny; ++y)
        for (Index x = 0; x < nx; ++x) {
            const auto node = static_cast<std::size_t>(x + nx * y);
            b.link_offset[node] = links;
            if (!fluid_node(x, y))
                continue;
            for (int q = 1; q < n_velocities; ++q) {
                if (fluid_node(x - cx(q), y - cy(q)))
                    continue;
                b.link_mask[node] |= 1u << q;
                b.fraction.push_back(0.15 + 0.7 * std::fmod(0.37 * links, 1.0));
                b.wall_velocity_z.push_back(0.0);
                ++links;
            }
            b.kind[node] = b.link_mask[node] != 0 ? 2 : 1; // boundary or bulk (geometry::NodeKind)
        }
    return b;
}

/// The fp16s populations after one TRT step with a body force, from a varied start, the
/// kernel taking `hint`.
std::vector<float> step_once(PopulationStorage storage, CellLaunch launch, CacheHint hint)
{
    Lattice<float> lattice(LatticeShape{nx, ny, nz, false}, disk_with_cut_links(), false, storage,
                           PopulationFormat::fp16s);
    if (storage == PopulationStorage::box)
        lattice.set_cell_launch(launch);
    const auto n = static_cast<std::size_t>(lattice.n_cells()); // the box layout
    std::vector<float> start(n_velocities * n);
    for (std::size_t e = 0; e < start.size(); ++e)
        start[e] = 0.01f * static_cast<float>(std::sin(0.7 * static_cast<double>(e)));
    lattice.load_populations(start);
    StepInputs<float> inputs;
    inputs.rates = make_collision_rates<float>(CollisionKind::trt, 0.8, 3.0 / 16.0);
    inputs.wall_rule = WallRuleKind::bouzidi;
    inputs.body_force[2] = 1e-5f;
    select_stream_collide<float>(CollisionKind::trt, WallRuleKind::bouzidi, false, false,
                                 hint)(lattice, inputs, 0, nz);
    lattice.swap();
    return lattice.populations_to_host();
}

TEST(PopulationAccess, TheStreamingHintWritesTheSameBitsAsPlainAccess)
{
    struct Case {
        PopulationStorage storage;
        CellLaunch launch;
    };
    for (const Case c : {Case{PopulationStorage::sparse, CellLaunch::box},
                         Case{PopulationStorage::box, CellLaunch::box},
                         Case{PopulationStorage::box, CellLaunch::fluid_cells}}) {
        SCOPED_TRACE("storage " + std::to_string(static_cast<int>(c.storage)) + ", launch " +
                     std::to_string(static_cast<int>(c.launch)));
        const std::vector<float> plain = step_once(c.storage, c.launch, CacheHint::keep);
        const std::vector<float> hinted = step_once(c.storage, c.launch, CacheHint::evict_first);
        ASSERT_EQ(plain.size(), hinted.size());
        // The fluid cells' populations (what solid cells hold is never read).
        const auto n_cells = static_cast<std::size_t>(nx * ny * nz);
        std::size_t differing = 0, compared = 0;
        for (std::size_t e = 0; e < plain.size(); ++e) {
            const auto node = static_cast<Index>(e % n_cells % static_cast<std::size_t>(nx * ny));
            if (!fluid_node(node % nx, node / nx))
                continue;
            ++compared;
            differing += std::memcmp(&plain[e], &hinted[e], sizeof(float)) != 0;
        }
        EXPECT_GT(compared, 0u);
        EXPECT_EQ(differing, 0u);
    }
}

TEST(PopulationAccess, TheStreamingHintIsRefusedWhereItIsNotBuilt)
{
    // Only the specialised fp32-arithmetic kernel without the force field has the hint.
    EXPECT_THROW(select_stream_collide<float>(CollisionKind::trt, WallRuleKind::bouzidi, true,
                                              false, CacheHint::evict_first),
                 std::exception);
    EXPECT_THROW(select_stream_collide<float>(CollisionKind::trt, WallRuleKind::bouzidi, false,
                                              true, CacheHint::evict_first),
                 std::exception);
    EXPECT_THROW(select_stream_collide<double>(CollisionKind::trt, WallRuleKind::bouzidi, false,
                                               false, CacheHint::evict_first),
                 std::exception);
}

} // namespace
} // namespace capflow::lbm
