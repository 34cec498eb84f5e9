// D3Q19 lattice: isotropy of the weights and the moments of the equilibrium.
#include "capflow/lbm/d3q19.hpp"
#include "capflow/lbm/kernels/equilibrium.hpp"
#include "capflow/lbm/kernels/mrt_basis.hpp"

#include <gtest/gtest.h>

namespace capflow::lbm {
namespace {

int c(int q, int a)
{
    return a == 0 ? cx(q) : (a == 1 ? cy(q) : cz(q));
}
double delta(int a, int b)
{
    return a == b ? 1.0 : 0.0;
}

// Sums of weights and small integers: exact to a few ulps.
constexpr double tight = 1e-15;

TEST(D3Q19, WeightMomentsAreIsotropic)
{
    double w0 = 0.0;
    for (int q = 0; q < n_velocities; ++q)
        w0 += weight(q);
    EXPECT_NEAR(w0, 1.0, tight);
    for (int a = 0; a < 3; ++a) {
        double first = 0.0;
        for (int q = 0; q < n_velocities; ++q)
            first += weight(q) * c(q, a);
        EXPECT_NEAR(first, 0.0, tight);
        for (int b = 0; b < 3; ++b) {
            double second = 0.0;
            for (int q = 0; q < n_velocities; ++q)
                second += weight(q) * c(q, a) * c(q, b);
            EXPECT_NEAR(second, cs2 * delta(a, b), tight);
            for (int g = 0; g < 3; ++g)
                for (int d = 0; d < 3; ++d) {
                    double fourth = 0.0;
                    for (int q = 0; q < n_velocities; ++q)
                        fourth += weight(q) * c(q, a) * c(q, b) * c(q, g) * c(q, d);
                    const double expected = cs2 * cs2 *
                                            (delta(a, b) * delta(g, d) + delta(a, g) * delta(b, d) +
                                             delta(a, d) * delta(b, g));
                    EXPECT_NEAR(fourth, expected, tight) << a << b << g << d;
                }
        }
    }
}

TEST(D3Q19, OppositeReversesVelocity)
{
    for (int q = 0; q < n_velocities; ++q) {
        const int p = opposite(q);
        EXPECT_EQ(opposite(p), q);
        EXPECT_EQ(cx(p), -cx(q));
        EXPECT_EQ(cy(p), -cy(q));
        EXPECT_EQ(cz(p), -cz(q));
        EXPECT_EQ(weight(p), weight(q));
    }
}

TEST(D3Q19, MrtBasisIsOrthogonal)
{
    for (int k = 0; k < n_moments; ++k)
        for (int l = 0; l < n_moments; ++l) {
            int dot = 0;
            for (int q = 0; q < n_velocities; ++q)
                dot += mrt_moment(k, q) * mrt_moment(l, q);
            EXPECT_EQ(dot, k == l ? mrt_norm2(k) : 0) << k << "," << l;
        }
}

TEST(Equilibrium, MomentsAreDensityMomentumAndStress)
{
    // Zeroth, first and second moments of f^eq: rho, rho u, rho cs2 I + rho u u
    // (exact for the second-order equilibrium on D3Q19).
    const Moments<double> m{0.03, 0.04, -0.02, 0.07};
    const double rho = 1.0 + m.density_deviation, u[3] = {m.ux, m.uy, m.uz};
    double zeroth = 0.0, first[3] = {0, 0, 0}, second[3][3] = {};
    for (int q = 0; q < n_velocities; ++q) {
        const double f = equilibrium_shifted(q, m) + weight(q);
        zeroth += f;
        for (int a = 0; a < 3; ++a) {
            first[a] += f * c(q, a);
            for (int b = 0; b < 3; ++b)
                second[a][b] += f * c(q, a) * c(q, b);
        }
    }
    EXPECT_NEAR(zeroth, rho, tight);
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(first[a], rho * u[a], tight);
        for (int b = 0; b < 3; ++b)
            EXPECT_NEAR(second[a][b], rho * cs2 * delta(a, b) + rho * u[a] * u[b], tight);
    }
}

} // namespace
} // namespace capflow::lbm
