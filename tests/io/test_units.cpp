// Units: the paper's definitions, and the refusal of unstable or inaccurate choices.
#include "capflow/core/error.hpp"
#include "capflow/io/units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace capflow::io {
namespace {

TEST(Units, PapersTubeAtReTen)
{
    // R/a0 = 2.5 at 16 cells per a0: D = 80 cells; Vmax = 0.05 gives nu = Vmax D/Re = 0.4.
    const Scene s = parse_scene("[flow]\nRe = 10.0\npulsation_frequency = 0.02\n"
                                "pulsation_amplitude = 2.0\nmax_velocity = 0.05\n",
                                "paper.toml");
    const LatticeUnits u = derive_units(s);
    EXPECT_DOUBLE_EQ(u.half_width, 40.0);
    EXPECT_DOUBLE_EQ(u.viscosity, 0.4);
    EXPECT_DOUBLE_EQ(u.tau, 1.7);
    EXPECT_DOUBLE_EQ(u.shear_rate, 0.05 / 160.0); // gamma_m = Vmax/(4R)
    EXPECT_DOUBLE_EQ(u.steps_per_t_star, 3200.0);
    EXPECT_DOUBLE_EQ(u.body_force0, 4.0 * 0.4 * 0.05 / 1600.0); // -dp0/dz = 4 mu Vmax/R^2
    EXPECT_NEAR(u.omega, 2.0 * std::numbers::pi * 0.02 / 3200.0, 1e-18);
    // alpha^2 = pi f* Re / 4 for the tube with these definitions.
    EXPECT_NEAR(u.womersley * u.womersley, std::numbers::pi * 0.02 * 10.0 / 4.0, 1e-12);
}

TEST(Units, RefusesMachAndTauOutsideTheLimits)
{
    // (1 + |A|) Vmax = 0.21 > 0.2.
    const Scene fast = parse_scene("[flow]\npulsation_frequency = 0.1\npulsation_amplitude = "
                                   "2.0\nmax_velocity = 0.07\n",
                                   "fast.toml");
    try {
        derive_units(fast);
        FAIL() << "Mach limit not enforced";
    } catch (const InputError& e) {
        EXPECT_EQ(e.key(), "flow.max_velocity");
        EXPECT_NE(std::string(e.what()).find("Mach"), std::string::npos);
    }
    // Re = 2000 on 80 cells at Vmax = 0.01: tau = 0.5012 < 0.505.
    const Scene viscous = parse_scene("[flow]\nRe = 2000.0\nmax_velocity = 0.01\n", "t.toml");
    EXPECT_THROW(derive_units(viscous), InputError);
}

TEST(Units, RefusesUnderResolvedPulsation)
{
    // f* = 90 at 3200 steps per t*: 35.6 steps per period.
    const Scene s =
        parse_scene("[flow]\npulsation_frequency = 90.0\npulsation_amplitude = 1.0\n", "p.toml");
    try {
        derive_units(s);
        FAIL() << "time resolution not enforced";
    } catch (const InputError& e) {
        EXPECT_EQ(e.key(), "flow.pulsation_frequency");
    }
}

TEST(Units, ShearDrive)
{
    const Scene s = parse_scene("[channel]\nshape = \"plates\"\nradius_over_a0 = 4.0\n"
                                "width_over_a0 = 2.0\ncells_per_a0 = 8\n[flow]\ndrive = "
                                "\"shear\"\nRe = 0.05\nmax_velocity = 0.02\n",
                                "shear.toml");
    const LatticeUnits u = derive_units(s);
    EXPECT_DOUBLE_EQ(u.shear_rate, 0.02 / 32.0);
    EXPECT_DOUBLE_EQ(u.viscosity, u.shear_rate * 64.0 / 0.05); // Re = gamma a0^2 / nu
    EXPECT_EQ(u.body_force0, 0.0);
    const geometry::Channel c = make_channel(s, u);
    EXPECT_DOUBLE_EQ(c.upper_wall_velocity, 0.02);
    EXPECT_DOUBLE_EQ(c.lower_wall_velocity, -0.02);
}

/// The key an InputError names, or "" where the scene is accepted.
std::string refused_key(const std::string& text)
{
    try {
        derive_units(parse_scene(text, "capsule.toml"));
    } catch (const InputError& e) {
        return e.key();
    }
    return "";
}

TEST(Units, RefusesACapsuleTheChannelOrTheKernelCannotHold)
{
    // a0 = 8 cells in a tube of R = 0.9 a0: the sphere is wider than the tube.
    EXPECT_EQ(refused_key("[channel]\nradius_over_a0 = 0.9\ncells_per_a0 = 8\n[capsule]\n"),
              "channel.radius_over_a0");
    // a0 = 3 cells with the 4-point kernel (4 cells of support): the stencils of the
    // membrane's opposite sides overlap everywhere inside; Roma's 3 cells fit.
    EXPECT_EQ(refused_key("[channel]\ncells_per_a0 = 3\n[capsule]\n"), "channel.cells_per_a0");
    EXPECT_EQ(refused_key("[channel]\ncells_per_a0 = 3\n[capsule]\n[numerics]\ndelta = "
                          "\"roma3\"\n"),
              "");
}

TEST(Units, CautionsNameTheMembraneChoicesThatRiskAccuracyOrStability)
{
    // The paper's Fig. 5 tube (16 cells per a0, tau = 1.7): Ca = 0.05, Skalak C = 100:
    // Gs = nu gamma a0 / Ca = 0.4 (0.05/160) 16 / 0.05 = 0.04, Ks = 201 Gs = 8.04.
    const std::string fig5 = "[flow]\nRe = 10.0\nmax_velocity = 0.05\n[capsule]\nCa = 0.05\n";
    const LatticeUnits paper = derive_units(parse_scene(fig5, "fig5.toml"));
    EXPECT_NEAR(paper.area_modulus, 201.0 * 0.04, 1e-12);
    // Level 4 on a0 = 16: the equal-area edge sqrt(4 pi/(5 sqrt 3)) 16/16 = 1.20 cells.
    EXPECT_NEAR(paper.mesh_spacing, 1.2046, 1e-4);
    EXPECT_TRUE(paper.cautions.empty());
    // Ca = 0.02: Ks = 20.1, above the stiffest membrane integrated stably.
    const LatticeUnits stiff = derive_units(parse_scene(
        "[flow]\nRe = 10.0\nmax_velocity = 0.05\n[capsule]\nCa = 0.02\n", "stiff.toml"));
    ASSERT_EQ(stiff.cautions.size(), 1u);
    EXPECT_EQ(stiff.cautions[0].rfind("capsule.Ca:", 0), 0u);
    // Level 2 on a0 = 16: edges of 4.8 cells, beyond the kernel's half-width of 2.
    const LatticeUnits coarse = derive_units(parse_scene(fig5 + "mesh_level = 2\n", "m.toml"));
    ASSERT_EQ(coarse.cautions.size(), 1u);
    EXPECT_EQ(coarse.cautions[0].rfind("capsule.mesh_level:", 0), 0u);
    // Level 5 on a0 = 16: edges of 0.60 cells, finer than the lattice.
    const LatticeUnits fine = derive_units(parse_scene(fig5 + "mesh_level = 5\n", "f.toml"));
    ASSERT_EQ(fine.cautions.size(), 1u);
    EXPECT_EQ(fine.cautions[0].rfind("capsule.mesh_level:", 0), 0u);
    // The paper's Fig. 2 at Ca = 0.05 (Re = 0.2, tau = 10): nu = 19/6, Vmax = Re nu / D,
    // gamma = Vmax / 160, Gs = nu gamma 16 / 0.05 = 0.05014, Ks = 201 Gs = 10.08: below
    // the general bound, above the one at tau > 5. At tau = 5 (nu = 1.5) Ks = 10.08
    // (1.5 / (19/6))^2 = 2.26: no caution.
    // A scene's units with one value put in at its "{}".
    const auto units_with = [](std::string text, const char* value) {
        text.replace(text.find("{}"), 2, value);
        return derive_units(parse_scene(text, "scene.toml"));
    };
    const std::string fig2 = "[flow]\nRe = 0.2\ntau = {}\n[capsule]\nCa = 0.05\n"
                             "initial_radial_position = 0.55\n[numerics]\ncollision = "
                             "\"mrt\"\n";
    const auto fig2_at = [&](const char* tau) {
        return units_with(fig2, tau);
    };
    const LatticeUnits fig2_tau10 = fig2_at("10.0");
    EXPECT_NEAR(fig2_tau10.area_modulus, 10.078, 1e-3);
    ASSERT_EQ(fig2_tau10.cautions.size(), 1u);
    EXPECT_EQ(fig2_tau10.cautions[0].rfind("flow.tau:", 0), 0u);
    const LatticeUnits fig2_tau5 = fig2_at("5.0");
    EXPECT_NEAR(fig2_tau5.area_modulus, 2.2616, 1e-3);
    EXPECT_TRUE(fig2_tau5.cautions.empty());
    // The paper's pulsatile Fig. 5 (A = 2): peak (1 + A) Vmax = 0.15, where the Mach term
    // of the time-step study's r_c/R is 7.6 % within t* <= 5, before the drive peaks;
    // Vmax = 0.025 (peak 0.075, 1.9 %) is below the caution.
    const std::string pulsatile = "[flow]\nRe = 10.0\npulsation_frequency = 0.02\n"
                                  "pulsation_amplitude = 2.0\nmax_velocity = {}\n[capsule]\n"
                                  "Ca = 0.05\n";
    const auto fig5_at = [&](const char* vmax) {
        return units_with(pulsatile, vmax);
    };
    const LatticeUnits fast = fig5_at("0.05");
    EXPECT_NEAR(fast.peak_velocity, 0.15, 1e-15);
    ASSERT_EQ(fast.cautions.size(), 1u);
    EXPECT_EQ(fast.cautions[0].rfind("flow.max_velocity:", 0), 0u);
    EXPECT_TRUE(fig5_at("0.025").cautions.empty());
    // The 3-point kernel at Fig. 5's Ks = 8.04 (blew up within 32 steps on the GPU) and
    // at Vmax = 0.025 (Ks = 8.04 / 4 = 2.01, ran to t* = 60).
    const LatticeUnits narrow =
        derive_units(parse_scene(fig5 + "[numerics]\ndelta = \"roma3\"\n", "r.toml"));
    ASSERT_EQ(narrow.cautions.size(), 1u);
    EXPECT_EQ(narrow.cautions[0].rfind("numerics.delta:", 0), 0u);
    const LatticeUnits narrow_slow = derive_units(
        parse_scene("[flow]\nRe = 10.0\nmax_velocity = 0.025\n[capsule]\nCa = 0.05\n[numerics]\n"
                    "delta = \"roma3\"\n",
                    "r2.toml"));
    EXPECT_NEAR(narrow_slow.area_modulus, 8.04 / 4.0, 1e-12);
    EXPECT_TRUE(narrow_slow.cautions.empty());
    // The neo-Hookean area modulus is 3 Gs (small-strain limit of its tensions).
    const LatticeUnits soft = derive_units(parse_scene(fig5 + "law = \"neo-hookean\"\n", "n.toml"));
    EXPECT_NEAR(soft.area_modulus, 3.0 * 0.04, 1e-12);
}

} // namespace
} // namespace capflow::io
