// A blown-up membrane node (NaN, or a coordinate far outside the lattice) must reach the
// run's blow-up watch, not a reach sized from it: before the reach was guarded, a node at
// z = -1e12 cast to int gave a negative slice count, and the spreading asked for exabytes
// (on the GPU: "CUDA error 2 (out of memory)" in place of the blow-up report).
#include "capflow/app/simulation.hpp"
#include "capflow/io/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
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

/// The blow-up watch's value (CapsuleStage::largest_value) of the scene's capsule, with
/// node 0's z set to `z` where given, restored and stepped three times (a step's reach
/// comes from the nodes of two steps before, so the last step's reach holds the node).
double watch_value_after(std::optional<double> z)
{
    Simulation<double> sim(small_capsule_scene(), parallel::Communicator::self());
    sim.advance();
    std::vector<Vec3> x = sim.capsule()->positions();
    if (z)
        x[0].z = *z;
    sim.capsule()->restore(x, sim.capsule()->forces(), sim.fluid());
    for (int s = 0; s < 3; ++s)
        sim.advance();
    return sim.capsule()->largest_value();
}

TEST(BlownUpReach, ANodeFarOutsideTheLatticeGivesTheWholeChannelNotANegativeSize)
{
    double blown_up = 0.0;
    EXPECT_NO_THROW(blown_up = watch_value_after(-1e12));
    // The watch sums |x - axis| and |F| over the nodes: ~830 for this healthy capsule
    // (162 nodes a few cells from the axis, forces far below 1). The far node's Skalak
    // force at a stretch of 1e12 is astronomically larger (or overflows); a factor of 1e3
    // is beyond any deformation a stable step makes.
    const double healthy = watch_value_after(std::nullopt);
    ASSERT_TRUE(std::isfinite(healthy));
    EXPECT_FALSE(blown_up < 1e3 * healthy);
}

TEST(BlownUpReach, ANaNNodeReachesTheWatchAsANonFiniteValue)
{
    double largest = 0.0;
    EXPECT_NO_THROW(largest = watch_value_after(std::numeric_limits<double>::quiet_NaN()));
    EXPECT_FALSE(std::isfinite(largest));
}

} // namespace
} // namespace capflow::app
