// Steady Poiseuille flow: tube convergence orders of the wall rules, and the exact
// plane Poiseuille parabola of TRT with Lambda = 3/16 on bounce-back walls.
#include "flow_case.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace capflow::validation {
namespace {

/// Tube of radius R cells, one cell long (the flow is z-invariant), tau = 0.8 at Re = 10:
/// diffusive scaling, so Vmax = Re nu / D falls as 1/R and the Mach error with it.
std::string tube_scene(int radius, const std::string& wall)
{
    return "[channel]\nshape = \"tube\"\nradius_over_a0 = 1.0\ncells_per_a0 = " +
           std::to_string(radius) + "\nlength_over_a0 = " + std::to_string(1.0 / radius) +
           "\nwall = \"" + wall + "\"\n[flow]\nRe = 10.0\ntau = 0.8\n";
}

template <class Real = double>
double tube_error(int radius, const std::string& wall, const std::string& numerics = "")
{
    app::FluidSimulation<Real> sim(
        io::parse_scene(tube_scene(radius, wall) + "[numerics]\n" + numerics, "tube"));
    // From the exact parabola, the departure decays with the slowest viscous mode,
    // e-folding time R^2/(j0^2 nu) = R^2/(5.78 nu); 3 R^2/nu is 17 e-foldings, which
    // leaves 4e-8 of the initial departure, far below the errors measured.
    const double nu = sim.units().viscosity;
    return run_for(sim, std::lround(3.0 * radius * radius / nu)).l2_error;
}

TEST(Poiseuille, TubeBounceBackConvergesAtFirstOrder)
{
    // The staircase wall of half-way bounce-back is first order on a curved wall; its
    // error scatters with how the circle cuts the lattice (R = 24 is worse than R = 16),
    // so the order is a least-squares fit over five radii: measured 1.44 (errors 4.2e-2
    // at R = 8 to 4.9e-3 at R = 32). [0.8, 1.8] holds first order with that scatter and
    // does not overlap the Bouzidi range below.
    const double radius[] = {8, 12, 16, 24, 32};
    double error[5];
    for (int k = 0; k < 5; ++k) {
        error[k] = tube_error(static_cast<int>(radius[k]), "bounce-back");
        std::printf("bounce-back R = %2.0f  L2 error %.4e\n", radius[k], error[k]);
    }
    const double order = convergence_order(radius, error, 5);
    std::printf("bounce-back order %.3f\n", order);
    EXPECT_GT(order, 0.8);
    EXPECT_LT(order, 1.8);
}

TEST(Poiseuille, TubeBouzidiConvergesAtSecondOrder)
{
    // Bouzidi's linear interpolation puts the wall on the circle: second order. Its
    // error scatters too (R = 24 above R = 16; pairs R, 2R give 2.2 and 1.9), so the
    // same five-radius fit is used: measured 2.45. [1.8, 3.2] is second order with that
    // scatter; at R = 16 the error must also be 10x below bounce-back's (measured 26x).
    const double radius[] = {8, 12, 16, 24, 32};
    double error[5];
    for (int k = 0; k < 5; ++k) {
        error[k] = tube_error(static_cast<int>(radius[k]), "bouzidi");
        std::printf("bouzidi R = %2.0f  L2 error %.4e\n", radius[k], error[k]);
    }
    const double order = convergence_order(radius, error, 5);
    std::printf("bouzidi order %.3f\n", order);
    EXPECT_GT(order, 1.8);
    EXPECT_LT(order, 3.2);
    EXPECT_LT(10.0 * error[2], tube_error(16, "bounce-back"));
}

TEST(Poiseuille, TubeWithFp16sPopulationsKeepsTheFp32Accuracy)
{
    // fp32 arithmetic with the populations stored in 16 bits (population_format.hpp),
    // rounded stochastically. Measured at R = 16: fp64 3.58e-4, fp32 3.58e-4, fp16s 4.15e-4
    // (1.16x); rounded to nearest instead, fp16s gave 3.11e-3 (8.7x), its rounding errors
    // repeating every step of the steady flow. Bound 1.5x: 29 % above the measured ratio,
    // 6x below nearest rounding's. fp32 must be fp64 to 5 % (measured 0.2 %).
    const double fp64 = tube_error<double>(16, "bouzidi");
    const double fp32 = tube_error<float>(16, "bouzidi", "precision = \"fp32\"\n");
    const double fp16s =
        tube_error<float>(16, "bouzidi", "precision = \"fp32\"\npopulation_format = \"fp16s\"\n");
    std::printf("R = 16 Bouzidi L2 error: fp64 %.4e, fp32 %.4e, fp16s %.4e\n", fp64, fp32, fp16s);
    EXPECT_LT(std::abs(fp32 - fp64), 0.05 * fp64);
    EXPECT_LT(fp16s, 1.5 * fp64);
}

std::string plates_scene(const std::string& collision, double tau)
{
    return "[channel]\nshape = \"plates\"\nradius_over_a0 = 1.0\nwidth_over_a0 = 0.25\n"
           "length_over_a0 = 0.125\ncells_per_a0 = 8\nwall = \"bounce-back\"\n[flow]\nRe = "
           "1.0\ntau = " +
           std::to_string(tau) + "\ninitial = \"rest\"\n[numerics]\ncollision = \"" + collision +
           "\"\n";
}

TEST(Poiseuille, PlatesAreExactForTrtMagicBounceBack)
{
    // With Lambda = 3/16 the half-way bounce-back wall is exactly at the half link for
    // the parabola (Ginzburg et al. 2008): from rest the steady state is the exact
    // profile to round-off, for any tau. Bound 1e-9: converged to 1e-12 in flow rate.
    for (const double tau : {0.6, 1.0, 2.5}) {
        app::FluidSimulation<double> sim(io::parse_scene(plates_scene("trt", tau), "plates"));
        const double error = run_to_steady(sim, 1e-13, 200).l2_error;
        std::printf("trt tau = %.2f: L2 error %.3e\n", tau, error);
        EXPECT_LT(error, 1e-9) << "tau " << tau;
    }
    // MRT uses the same magic relation for its odd moments, but its energy modes relax
    // at s_e = 1.19, s_eps = 1.4 instead of 1/tau and see the O(u.F) part of the Guo
    // source: no longer exact, measured 1.1e-6. Bound 1e-5: still 4 orders below BGK.
    app::FluidSimulation<double> mrt(io::parse_scene(plates_scene("mrt", 1.5), "plates"));
    EXPECT_LT(run_to_steady(mrt, 1e-13, 200).l2_error, 1e-5);
}

TEST(Poiseuille, PlatesBgkWallSlipGrowsWithTau)
{
    // BGK's bounce-back wall moves with tau: a slip of O(tau^2/H^2) (He, Zou, Luo &
    // Dembo 1997, doi:10.1007/BF02181482); measured 0.11 at tau = 2.5 and H = 8. A
    // scheme that hid it (TRT rates by mistake) would give 1e-13: bound 1e-2.
    app::FluidSimulation<double> sim(io::parse_scene(plates_scene("bgk", 2.5), "plates"));
    const double error = run_to_steady(sim, 1e-13, 200).l2_error;
    std::printf("bgk tau = 2.5: L2 error %.3e\n", error);
    EXPECT_GT(error, 1e-2);
}

} // namespace
} // namespace capflow::validation
