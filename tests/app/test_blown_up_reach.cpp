// A blown-up membrane node (NaN, or a coordinate far outside the lattice) must reach the
// run's blow-up watch, not a reach sized from it: before the reach was guarded, a node at
// z = -1e12 cast to int gave a negative slice count, and the spreading asked for exabytes
// (on the GPU: "CUDA error 2 (out of memory)" in place of the blow-up report).
#include "capflow/app/simulation.hpp"
#include "capflow/io/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace capflow::app {
namespace {

io::Scene small_capsule_scene()
{
    return io::parse_scene(R"(
[channel]
radius_over_a0 = 2.5
length_over_a0 = 8.0
cells_per_a0 = 4
[flow]
Re = 10.0
[capsule]
Ca = 0.2
initial_radial_position = 0.3
mesh_level = 2
[run]
t_star_end = 1.0
)",
                           "blown_up.toml");
}

/// The scene's capsule with node 0's z set to `z`, restored and stepped twice (the reach
/// of a step comes from the nodes of two steps before).
double largest_value_after_blow_up(double z)
{
    Simulation<double> sim(small_capsule_scene(), parallel::Communicator::self());
    sim.advance();
    std::vector<Vec3> x = sim.capsule()->positions();
    x[0].z = z;
    sim.capsule()->restore(x, sim.capsule()->forces(), sim.fluid());
    for (int s = 0; s < 3; ++s)
        sim.advance();
    return sim.capsule()->largest_value();
}

TEST(BlownUpReach, ANodeFarOutsideTheLatticeGivesTheWholeChannelNotANegativeSize)
{
    double largest = 0.0;
    EXPECT_NO_THROW(largest = largest_value_after_blow_up(-1e12));
    // The watch's value: the far node's force grows with its stretch (1e12 cells) or
    // overflows; a healthy capsule's is below 1e3 (coordinates of tens of cells, lattice
    // forces far below 1).
    EXPECT_FALSE(largest < 1e6);
}

TEST(BlownUpReach, ANaNNodeReachesTheWatchAsANonFiniteValue)
{
    double largest = 0.0;
    EXPECT_NO_THROW(largest =
                        largest_value_after_blow_up(std::numeric_limits<double>::quiet_NaN()));
    EXPECT_FALSE(std::isfinite(largest));
}

} // namespace
} // namespace capflow::app
