// Plane Couette flow between plates moving at +-U: the linear profile is exact for
// bounce-back with moving walls (half-way walls at integer H) and for Bouzidi (s = 1/2).
#include "flow_case.hpp"

#include <gtest/gtest.h>

namespace capflow::validation {
namespace {

double couette_error(const std::string& wall, const std::string& collision)
{
    const std::string scene =
        "[channel]\nshape = \"plates\"\nradius_over_a0 = 1.0\nwidth_over_a0 = 0.25\n"
        "length_over_a0 = 0.125\ncells_per_a0 = 8\nwall = \"" +
        wall +
        "\"\n[flow]\ndrive = \"shear\"\nRe = 0.5\nmax_velocity = 0.02\ninitial = "
        "\"rest\"\n[numerics]\ncollision = \"" +
        collision + "\"\n";
    app::FluidSimulation<double> sim(io::parse_scene(scene, "couette"));
    // The flow rate of Couette flow is zero: watch the centreline-free measure instead,
    // the error itself, until it stops changing.
    app::FlowSample last = sim.sample();
    for (int chunk = 0; chunk < 400; ++chunk) {
        for (int s = 0; s < 200; ++s)
            sim.advance();
        const app::FlowSample next = sim.sample();
        if (std::abs(next.l2_error - last.l2_error) < 1e-14)
            return next.l2_error;
        last = next;
    }
    return last.l2_error;
}

TEST(Couette, LinearProfileIsExactOnMovingWalls)
{
    // From rest to the steady linear profile: for BGK and TRT only round-off and the
    // convergence threshold remain (bound 1e-10; a wrong sign or factor in the
    // moving-wall term gives errors of order 1).
    for (const char* collision : {"bgk", "trt"}) {
        EXPECT_LT(couette_error("bounce-back", collision), 1e-10) << collision;
        EXPECT_LT(couette_error("bouzidi", collision), 1e-10) << collision;
    }
    // MRT's energy modes (s_e = 1.19 instead of 1/tau) carry the O(U^2) equilibrium
    // energy of the sheared flow to the wall: measured 1.6e-6 at U = 0.02. Bound 1e-5.
    EXPECT_LT(couette_error("bounce-back", "mrt"), 1e-5);
    EXPECT_LT(couette_error("bouzidi", "mrt"), 1e-5);
}

} // namespace
} // namespace capflow::validation
