// The flow sample, summed slice by slice on the device: a blow-up is located at the first
// non-finite cell in the order of the slices and their sections, not at a later one.
#include "capflow/app/fluid_simulation.hpp"
#include "capflow/io/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace capflow::app {
namespace {

TEST(FlowSample, ABlowUpIsLocatedAtTheFirstNonFiniteCellInSliceOrder)
{
    const io::Scene scene = io::parse_scene(R"(
[channel]
radius_over_a0 = 2.5
length_over_a0 = 4.0
cells_per_a0 = 4
[flow]
Re = 10.0
)",
                                            "sample.toml");
    FluidSimulation<double> fluid(scene, false, parallel::Communicator::self());
    const geometry::Channel& channel = fluid.channel();
    const int nx = channel.nx, ny = channel.ny, nz = channel.nz;
    // The rest population alone is pulled from the cell itself: a NaN there makes only
    // that cell's velocity NaN. Two such cells, a later slice's first in its section.
    const auto n_slab = static_cast<std::size_t>(nx) * ny * nz;
    std::vector<double> slab = fluid.slab_populations();
    const auto place = [&](int i, int j, int k) {
        return (static_cast<std::size_t>(k) * ny + j) * nx + i;
    };
    const int ci = nx / 2, cj = ny / 2;
    ASSERT_LT(place(ci, cj, 3), n_slab);
    slab[place(ci + 2, cj - 1, 3)] = std::numeric_limits<double>::quiet_NaN();
    slab[place(ci - 3, cj - 4, 7)] = std::numeric_limits<double>::quiet_NaN();
    fluid.restore(slab, fluid.step(), fluid.target_mass());

    const FlowSample s = fluid.sample();
    EXPECT_TRUE(std::isnan(s.max_velocity));
    EXPECT_EQ(s.max_velocity_cell[0], ci + 2);
    EXPECT_EQ(s.max_velocity_cell[1], cj - 1);
    EXPECT_EQ(s.max_velocity_cell[2], 3);
}

} // namespace
} // namespace capflow::app
