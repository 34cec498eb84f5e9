// A capsule in flow against published numbers: the neo-Hookean capsule in simple shear
// (boundary-integral results) and the axial focusing of the paper's Fig. 2 (coarsened).
#include "capflow/analysis/trajectory.hpp"
#include "capflow/app/simulation.hpp"
#include "capflow/io/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace capflow::validation {
namespace {

struct Trajectory {
    std::vector<double> t, r, d12, d_shear, volume_error;
};

Trajectory run_capsule(const std::string& text, double sample_every)
{
    const io::Scene scene = io::parse_scene(text, "capsule.toml");
    app::Simulation<double> sim(scene);
    const io::LatticeUnits& u = sim.fluid().units();
    const long interval = std::lround(sample_every * u.steps_per_t_star);
    Trajectory tr;
    while (true) {
        const app::CapsuleSample s = sim.capsule()->sample();
        tr.t.push_back(sim.fluid().t_star());
        tr.r.push_back(s.r_over_R);
        tr.d12.push_back(s.d12);
        tr.d_shear.push_back(s.d_shear_plane);
        tr.volume_error.push_back(s.volume_error);
        if (sim.fluid().step() >= u.n_steps)
            break;
        for (long k = 0; k < interval && sim.fluid().step() < u.n_steps; ++k)
            sim.advance();
        EXPECT_EQ(sim.capsule()->nodes_outside(), 0) << "t* = " << sim.fluid().t_star();
    }
    return tr;
}

TEST(CapsuleShear, NeoHookeanTaylorParameterMatchesBoundaryIntegralResults)
{
    // Simple shear gamma t* up to 8, neo-Hookean, lambda = 1, Re = 0.05 (Stokes).
    // Published D in the shear plane at Ca_E = mu gamma a / E_s = 0.05, where their
    // modulus E_s = 3 Gs (Pozrikidis' neo-Hookean tension (E_s/3)/(l1 l2) (l1^2 - ...)):
    // Doddi & Bagchi 2008, 0.277 (steady); Ramanujan & Pozrikidis 1998, 0.261.
    // Here Ca = mu gamma a0 / Gs = 3 x 0.05 = 0.15. At a0 = 5 cells between plates
    // 8 a0 apart the measured D is 0.2825 (0.2933 with plates 6 a0 apart, 0.2906 at
    // a0 = 7: the residue is confinement, not resolution). Bound: 5 % of Doddi & Bagchi.
    const Trajectory tr = run_capsule(R"(
[channel]
shape = "plates"
radius_over_a0 = 4.0
width_over_a0 = 6.0
length_over_a0 = 6.0
cells_per_a0 = 5
wall = "bounce-back"
[flow]
drive = "shear"
Re = 0.05
max_velocity = 0.02
[capsule]
law = "neo-hookean"
Ca = 0.15
mesh_level = 3
[run]
t_star_end = 8.0
)",
                                      0.5);
    const double d_final = tr.d_shear.back();
    EXPECT_NEAR(d_final, 0.277, 0.05 * 0.277);
    // Steady: the last two samples (t* = 7.5 and 8) differ by less than 0.5 %.
    EXPECT_NEAR(tr.d_shear[tr.d_shear.size() - 2], d_final, 0.005 * d_final);
    for (const double e : tr.volume_error)
        EXPECT_LT(std::abs(e), 1e-5); // the paper's 1e-3 %
}

TEST(CapsuleTube, SoftCapsuleFocusesExponentiallyTowardTheAxis)
{
    // The paper's Fig. 2 case (Skalak C = 100, Re = 0.2, Ca = 1.2, R/a0 = 2.5, released
    // at r_c0/R = 0.55), coarsened to 8 cells per a0 (16 per diameter, a 1-cell gap to
    // the wall) and a 4 a0 long channel, for 1.5 t*. The capsule must move toward the
    // axis at every sample after the first, and ln r* must be straight in t*: the fit
    // r* = C2 exp(-C1 t*) has C1 > 0 (measured 0.133), C2 near r_c0 (0.549) and an RMS
    // residual of ln r* of 0.0099; bound 0.02. The volume stays within the paper's 1e-3 %.
    const Trajectory tr = run_capsule(R"(
[channel]
shape = "tube"
radius_over_a0 = 2.5
length_over_a0 = 4.0
cells_per_a0 = 8
wall = "bouzidi"
[flow]
Re = 0.2
tau = 10.0
[capsule]
law = "skalak"
Ca = 1.2
bending_modulus = 7.8e-3
initial_radial_position = 0.55
mesh_level = 3
[run]
t_star_end = 1.5
)",
                                      0.1);
    for (std::size_t i = 2; i < tr.r.size(); ++i)
        EXPECT_LT(tr.r[i], tr.r[i - 1]) << "t* = " << tr.t[i];
    const analysis::ExponentialFit fit =
        analysis::fit_exponential(tr.t, tr.r, 0.0, tr.t.back(), 1.0 / 20.0);
    EXPECT_GT(fit.c1, 0.08);
    EXPECT_NEAR(fit.c2, 0.55, 0.02);
    EXPECT_LT(fit.rms_log_residual, 0.02);
    for (const double e : tr.volume_error)
        EXPECT_LT(std::abs(e), 1e-5);
}

} // namespace
} // namespace capflow::validation
