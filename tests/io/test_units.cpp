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

} // namespace
} // namespace capflow::io
