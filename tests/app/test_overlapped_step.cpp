// The step that runs the capsule's coupling beside the unforced fluid slices gives the
// step that runs them one after the other, bitwise: populations and membrane nodes.
#include "capflow/app/simulation.hpp"
#include "capflow/io/scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace capflow::app {
namespace {

TEST(OverlappedStep, EqualsTheCouplingThenTheFluidBitwiseAcrossThePeriodicEnd)
{
    // Released at z0 = 0.97 L, the capsule's reach wraps through the periodic end: the
    // forced slices are two runs, at both ends of the lattice, and the unforced slices
    // one run between them. The pulsatile drive changes the body force every step.
    const io::Scene scene = io::parse_scene(R"(
[channel]
radius_over_a0 = 2.5
length_over_a0 = 8.0
cells_per_a0 = 4
[flow]
Re = 10.0
pulsation_frequency = 0.5
pulsation_amplitude = 1.0
[capsule]
Ca = 0.2
bending_modulus = 7.8e-3
initial_radial_position = 0.3
initial_axial_position = 0.97
mesh_level = 3
[run]
t_star_end = 1.0
)",
                                            "overlap.toml");
    Simulation<double> overlapped(scene, parallel::Communicator::self());
    Simulation<double> in_sequence(scene, parallel::Communicator::self());
    for (int s = 0; s < 150; ++s) {
        overlapped.advance();
        in_sequence.advance_in_sequence();
    }
    // Every stage is deterministic (the spreading adds in fixed point), so the two runs
    // agree bitwise on any thread count. Coupling that read or wrote out of order would
    // differ by the spread force itself: forcing the slices before the coupling gives
    // 1e-4 in the populations and 6e-3 in the node positions.
    const std::vector<double> f = overlapped.fluid().slab_populations();
    const std::vector<double> g = in_sequence.fluid().slab_populations();
    ASSERT_EQ(f.size(), g.size());
    double population_difference = 0.0;
    for (std::size_t i = 0; i < f.size(); ++i)
        population_difference = std::max(population_difference, std::abs(f[i] - g[i]));
    EXPECT_EQ(population_difference, 0.0);
    const std::vector<Vec3> x = overlapped.capsule()->positions();
    const std::vector<Vec3> y = in_sequence.capsule()->positions();
    double node_difference = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
        node_difference = std::max(node_difference, norm(x[i] - y[i]));
    EXPECT_EQ(node_difference, 0.0);
    // The capsule felt the flow: its nodes are no longer where they started.
    EXPECT_GT(overlapped.capsule()->sample().z_over_D, 0.97 * 8.0 / 5.0);
}

} // namespace
} // namespace capflow::app
