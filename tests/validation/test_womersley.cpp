// Pulsatile tube flow against the exact Womersley solution, with the paper's drive
// A = 2: the space-time profile error and the phase of the flow rate.
#include "capflow/analysis/exact_flow.hpp"
#include "flow_case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace capflow::validation {
namespace {

struct PeriodErrors {
    /// RMS over the last period of |u - u_exact|, over the period's largest |u_exact|:
    /// the instantaneous ratio spikes where the A = 2 flow reverses and |u_exact| -> 0.
    double l2_error = 0.0;
    double phase_lag_deg = 0.0; ///< flow rate phase, exact minus simulated
    double amplitude_ratio = 0.0;
};

/// Tube of radius R cells with alpha^2 = pi f* Re / 4 (units.hpp); runs `periods`
/// periods from the developed exact state and measures the last one.
template <class Real = double>
PeriodErrors womersley_run(int radius, double alpha, const std::string& wall, int periods,
                           const std::string& numerics = "")
{
    const double reynolds = 10.0;
    const double frequency = 4.0 * alpha * alpha / (std::numbers::pi * reynolds);
    const std::string scene =
        "[channel]\nshape = \"tube\"\nradius_over_a0 = 1.0\ncells_per_a0 = " +
        std::to_string(radius) + "\nlength_over_a0 = " + std::to_string(1.0 / radius) +
        "\nwall = \"" + wall + "\"\n[flow]\nRe = 10.0\ntau = 0.8\npulsation_amplitude = 2.0\n" +
        "pulsation_frequency = " + std::to_string(frequency) + "\n[numerics]\n" + numerics;
    app::FluidSimulation<Real> sim(io::parse_scene(scene, "womersley"));
    EXPECT_NEAR(sim.units().womersley, alpha, 1e-4 * alpha);
    const double period = 2.0 * std::numbers::pi / sim.units().omega;
    const long n_steps = std::lround(periods * period);
    const long n_samples = 64;
    const long first_sample = std::lround((periods - 1) * period);
    std::vector<double> t, q, qe;
    double error2 = 0.0, exact_peak = 0.0;
    while (sim.step() < first_sample)
        sim.advance();
    for (long k = 0; k < n_samples; ++k) {
        const long target = first_sample + (n_steps - first_sample) * k / n_samples;
        while (sim.step() < target)
            sim.advance();
        const app::FlowSample s = sim.sample();
        t.push_back(static_cast<double>(s.step));
        q.push_back(s.flow_rate);
        qe.push_back(s.flow_rate_exact);
        error2 += s.error_norm * s.error_norm;
        exact_peak = std::max(exact_peak, s.exact_norm);
    }
    const auto h = analysis::first_harmonic(t.data(), q.data(), n_samples, sim.units().omega);
    const auto he = analysis::first_harmonic(t.data(), qe.data(), n_samples, sim.units().omega);
    PeriodErrors e;
    e.l2_error = std::sqrt(error2 / n_samples) / exact_peak;
    e.phase_lag_deg = std::remainder((he.phase - h.phase) * 180.0 / std::numbers::pi, 360.0);
    e.amplitude_ratio = h.amplitude / he.amplitude;
    std::printf("alpha = %4.1f R = %2d %-11s: L2 %.3e, phase lag %+.3f deg, amplitude %.5f\n",
                alpha, radius, wall.c_str(), e.l2_error, e.phase_lag_deg, e.amplitude_ratio);
    return e;
}

TEST(Womersley, AlphaOneFollowsTheExactSolution)
{
    // alpha = 1, R = 16, Bouzidi. Convergence study (docs/validation.md): period error
    // 1.9e-3 at R = 8, 2.1e-4 at R = 16; bounce-back gives 5.5e-3 at R = 16. Bound 5e-4:
    // 2.3x the measured value, 4x below R = 8 and 10x below bounce-back, so a lost order
    // or a wrong wall fails. Flow-rate phase: measured -0.005 deg (-0.027 at R = 8);
    // bound 0.05 deg (1/7200 of a period). Amplitude: measured 1.0003; bound 1e-3.
    const PeriodErrors e = womersley_run(16, 1.0, "bouzidi", 2);
    EXPECT_LT(e.l2_error, 5e-4);
    EXPECT_LT(std::abs(e.phase_lag_deg), 0.05);
    EXPECT_NEAR(e.amplitude_ratio, 1.0, 1e-3);
}

TEST(Womersley, AlphaTenResolvesTheStokesLayer)
{
    // alpha = 10: the Stokes layer is R/alpha = 3.2 cells thick at R = 32 and the
    // oscillating flow lags the drive by 84 deg. Period error: 1.3e-3 at R = 16,
    // 3.3e-4 at R = 32 (order 1.96); bounce-back 4.5e-3 at R = 32. Bound 7e-4: 2x the
    // measured value and half the R = 16 value. Phase: measured -0.004 deg (-0.06 at
    // R = 16); bound 0.05 deg. Amplitude: measured 1.0002; bound 1e-3.
    const PeriodErrors e = womersley_run(32, 10.0, "bouzidi", 3);
    EXPECT_LT(e.l2_error, 7e-4);
    EXPECT_LT(std::abs(e.phase_lag_deg), 0.05);
    EXPECT_NEAR(e.amplitude_ratio, 1.0, 1e-3);
}

TEST(Womersley, Fp16sPopulationsFollowTheExactSolution)
{
    // The alpha = 1 case above with fp32 arithmetic and 16-bit populations, rounded
    // stochastically: the same bounds. Measured: L2 2.48e-4 (fp64 2.1e-4), phase -0.004
    // deg, amplitude 1.0003; rounded to nearest instead, L2 3.5e-3, 7x over the bound.
    const PeriodErrors e = womersley_run<float>(
        16, 1.0, "bouzidi", 2, "precision = \"fp32\"\npopulation_format = \"fp16s\"\n");
    EXPECT_LT(e.l2_error, 5e-4);
    EXPECT_LT(std::abs(e.phase_lag_deg), 0.05);
    EXPECT_NEAR(e.amplitude_ratio, 1.0, 1e-3);
}

} // namespace
} // namespace capflow::validation
