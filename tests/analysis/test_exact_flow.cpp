// The exact references: Bessel functions of the Womersley argument, the Womersley
// profile in its small- and large-alpha limits, and flow rates against quadrature.
#include "capflow/analysis/bessel.hpp"
#include "capflow/analysis/exact_flow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

namespace capflow::analysis {
namespace {

using cplx = std::complex<double>;

cplx womersley_argument(double alpha)
{
    return alpha * std::exp(cplx(0.0, 0.75 * std::numbers::pi));
}

void expect_relative(cplx value, cplx reference, double tolerance)
{
    EXPECT_LT(std::abs(value - reference) / std::abs(reference), tolerance)
        << value << " vs " << reference;
}

TEST(Bessel, MatchesReferenceValuesOfTheWomersleyArgument)
{
    // J0(alpha i^{3/2}) = ber + i bei and J1 from SciPy's jv (AMOS library), 16 digits.
    // The series keeps 1e-12 relative to alpha = 20 (bessel.hpp).
    expect_relative(bessel_j0(womersley_argument(1.0)), {0.984381781213087, 0.24956604003665972},
                    1e-14);
    expect_relative(bessel_j1(womersley_argument(1.0)), {-0.3958682610197113, 0.3075566313755365},
                    1e-14);
    expect_relative(bessel_j0(womersley_argument(5.0)), {-6.230082478666357, 0.1160343815502014},
                    1e-13);
    expect_relative(bessel_j0(womersley_argument(10.0)), {138.84046594163271, 56.37045855390656},
                    1e-12);
    expect_relative(bessel_j1(womersley_argument(10.0)), {-59.47761042626325, 131.878639175687},
                    1e-12);
    expect_relative(bessel_j0(womersley_argument(20.0)), {47489.37026506194, 114775.19736006623},
                    1e-12);
    expect_relative(bessel_j1(womersley_argument(20.0)), {-113602.5189866505, 44584.374704003996},
                    1e-12);
}

geometry::Channel tube(double radius)
{
    return geometry::make_channel(geometry::Shape::tube, radius, 0.0, 1);
}

TEST(Womersley, SmallAlphaIsQuasiSteadyPoiseuille)
{
    // alpha = 0.05: the flow follows the pressure gradient; the first correction to
    // F(t)/F0 times the parabola is alpha^2 (3 - 4 r^2/R^2 + r^4/R^4)/16 of the oscillating
    // part (Womersley's expansion), at most 3 alpha^2/16 = 4.7e-4: bound 5e-4.
    const double R = 10.0, nu = 0.1, F0 = 1e-5, A = 2.0;
    const double omega = 0.05 * 0.05 * nu / (R * R);
    const auto flow = ExactFlow::make(tube(R), nu, {F0, A, omega});
    ASSERT_TRUE(flow);
    EXPECT_NEAR(flow->womersley(), 0.05, 1e-14);
    const double vmax = F0 * R * R / (4.0 * nu);
    for (const double phase : {0.3, 1.2, 2.5, 4.0}) {
        const double t = phase / omega;
        for (const double r : {0.0, 3.0, 7.0}) {
            const double quasi = vmax * (1.0 - r * r / (R * R)) * (1.0 + A * std::sin(phase));
            EXPECT_NEAR(flow->velocity(r, 0.0, t), quasi, 5e-4 * A * vmax);
        }
    }
}

TEST(Womersley, LargeAlphaCoreMovesAsAPlug)
{
    // alpha = 20: outside the Stokes layer (thickness R/alpha) the oscillating part is
    // the inviscid plug -(A F0/omega) cos(omega t); J0(0)/J0(kR) ~ 1e-5 is the remainder.
    const double R = 10.0, nu = 0.1, F0 = 1e-5, A = 2.0;
    const double omega = 400.0 * nu / (R * R);
    const auto flow = ExactFlow::make(tube(R), nu, {F0, A, omega});
    ASSERT_TRUE(flow);
    const double vmax = F0 * R * R / (4.0 * nu);
    const double plug = A * F0 / omega;
    for (const double phase : {0.0, 0.7, 2.0}) {
        const double t = phase / omega;
        const double expected = vmax - plug * std::cos(phase);
        EXPECT_NEAR(flow->velocity(0.0, 0.0, t), expected, 2e-5 * plug);
    }
}

TEST(Womersley, FlowRateEqualsIntegralOfProfile)
{
    // Midpoint quadrature in r with 20000 intervals: error below 1e-8 relative.
    const double R = 8.0, nu = 0.05, F0 = 2e-5, A = -2.0;
    for (const double alpha : {1.0, 10.0}) {
        const double omega = alpha * alpha * nu / (R * R);
        const auto flow = ExactFlow::make(tube(R), nu, {F0, A, omega});
        for (const double t : {0.0, 0.4 / omega, 2.1 / omega}) {
            const int n = 20000;
            double q = 0.0;
            for (int k = 0; k < n; ++k) {
                const double r = (k + 0.5) * R / n;
                q += flow->velocity(r, 0.0, t) * 2.0 * std::numbers::pi * r * R / n;
            }
            EXPECT_NEAR(flow->flow_rate(t) / q, 1.0, 1e-8) << alpha;
        }
    }
}

TEST(Womersley, PlatesFlowRateEqualsIntegralOfProfile)
{
    geometry::Channel plates = geometry::make_channel(geometry::Shape::plates, 6.0, 1.0, 1);
    const double nu = 0.1, F0 = 1e-5, omega = 25.0 * nu / 36.0;
    const auto flow = ExactFlow::make(plates, nu, {F0, 2.0, omega});
    const int n = 20000;
    const double t = 1.3 / omega;
    double q = 0.0;
    for (int k = 0; k < n; ++k) {
        const double y = -6.0 + (k + 0.5) * 12.0 / n;
        q += flow->velocity(0.0, y, t) * 12.0 / n;
    }
    EXPECT_NEAR(flow->flow_rate(t) / q, 1.0, 1e-8);
}

TEST(Harmonic, RecoversAmplitudeAndPhase)
{
    std::vector<double> t, y;
    const double omega = 0.01;
    for (int k = 0; k < 200; ++k) {
        t.push_back(k * 5.0);
        y.push_back(3.0 + 1.5 * std::sin(omega * t.back() + 0.4));
    }
    const Harmonic h = first_harmonic(t.data(), y.data(), 200, omega);
    EXPECT_NEAR(h.amplitude, 1.5, 1e-12);
    EXPECT_NEAR(h.phase, 0.4, 1e-12);
}

} // namespace
} // namespace capflow::analysis
