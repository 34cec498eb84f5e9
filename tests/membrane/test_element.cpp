// One linear element under uniform stretch: its nodal forces carry the analytic
// principal tensions of the Skalak and neo-Hookean laws.
#include "capflow/membrane/element.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace capflow::membrane {
namespace {

// A general reference triangle in the z = 0 plane.
const Vec3 X[3] = {{0.0, 0.0, 0.0}, {1.3, 0.2, 0.0}, {0.4, 0.9, 0.0}};

/// Stretches the triangle by eta1 along x and eta2 along y, tilts it out of the
/// plane (a rigid rotation must not matter), and returns the tension along x
/// measured from the nodal forces: the virtual work of d eta1 gives
/// tau1 = dW/d eta1 / (eta2 A0) = -sum_a F_a . dx_a/d eta1 / (eta2 A0).
double tension_from_forces(const MembraneLaw& law, double eta1, double eta2, ElementStrain* strain)
{
    const ReferenceElement ref = make_reference_element(X[0], X[1], X[2]);
    const double c = std::cos(0.7), s = std::sin(0.7);
    const auto rotate = [&](const Vec3& v) {
        return Vec3{v.x, c * v.y - s * v.z, s * v.y + c * v.z};
    };
    Vec3 x[3], dx[3];
    for (int a = 0; a < 3; ++a) {
        x[a] = rotate({eta1 * X[a].x, eta2 * X[a].y, 0.0});
        dx[a] = rotate({X[a].x, 0.0, 0.0});
    }
    Vec3 f[3];
    element_forces(law, ref, x[0], x[1], x[2], f);
    *strain = element_strain(ref, x[0], x[1], x[2]);
    double work = 0.0;
    for (int a = 0; a < 3; ++a)
        work -= dot(f[a], dx[a]);
    return work / (eta2 * ref.area);
}

TEST(Element, UniaxialStretchGivesTheAnalyticTensions)
{
    // Uniaxial: tau2 = 0 fixes the lateral stretch. Neo-Hookean: eta2 = eta1^(-1/2),
    // tau1/Gs = eta1^(3/2) (1 - eta1^-3). Skalak: eta2^2 = (1 + C eta1^2)/(1 + C eta1^4).
    // A linear element is exact for uniform strain: agreement to round-off (1e-12).
    for (const double eta1 : {1.05, 1.5, 2.0}) {
        MembraneLaw nh{LawKind::neo_hookean, 2.0, 0.0};
        ElementStrain s;
        const double eta2_nh = 1.0 / std::sqrt(eta1);
        const double tau_nh = tension_from_forces(nh, eta1, eta2_nh, &s);
        EXPECT_NEAR(tau_nh, 2.0 * std::pow(eta1, 1.5) * (1.0 - std::pow(eta1, -3.0)), 1e-12);
        EXPECT_NEAR(principal_tension(nh, eta2_nh, eta1), 0.0, 1e-12);
        EXPECT_NEAR(s.eta1, eta1, 1e-12);
        EXPECT_NEAR(s.eta2, eta2_nh, 1e-12);

        MembraneLaw sk{LawKind::skalak, 2.0, 10.0};
        const double c = sk.skalak_c;
        const double eta2_sk = std::sqrt((1.0 + c * eta1 * eta1) / (1.0 + c * std::pow(eta1, 4)));
        const double tau_sk = tension_from_forces(sk, eta1, eta2_sk, &s);
        const double expected =
            2.0 * eta1 / eta2_sk *
            (eta1 * eta1 - 1.0 + c * eta2_sk * eta2_sk * (eta1 * eta1 * eta2_sk * eta2_sk - 1.0));
        EXPECT_NEAR(tau_sk, expected, 1e-12 * std::abs(expected));
        EXPECT_NEAR(principal_tension(sk, eta1, eta2_sk), expected, 1e-12 * std::abs(expected));
        EXPECT_NEAR(principal_tension(sk, eta2_sk, eta1), 0.0, 1e-10);
    }
}

TEST(Element, EquibiaxialStretchGivesTheAnalyticTensions)
{
    // Equibiaxial eta1 = eta2 = eta: Skalak tau/Gs = eta^2 - 1 + C eta^2 (eta^4 - 1),
    // neo-Hookean tau/Gs = 1 - eta^-6. Exact for a linear element (round-off bound).
    for (const double eta : {1.01, 1.1, 1.3}) {
        ElementStrain s;
        MembraneLaw sk{LawKind::skalak, 1.0, 100.0};
        const double expected_sk = eta * eta - 1.0 + 100.0 * eta * eta * (std::pow(eta, 4) - 1.0);
        EXPECT_NEAR(tension_from_forces(sk, eta, eta, &s), expected_sk, 1e-12 * expected_sk);
        MembraneLaw nh{LawKind::neo_hookean, 1.0, 0.0};
        EXPECT_NEAR(tension_from_forces(nh, eta, eta, &s), 1.0 - std::pow(eta, -6.0), 1e-13);
        EXPECT_NEAR(s.i1, 2.0 * eta * eta - 2.0, 1e-13);
        EXPECT_NEAR(s.i2, std::pow(eta, 4) - 1.0, 1e-13);
    }
}

TEST(Element, RigidMotionCarriesNoForce)
{
    const ReferenceElement ref = make_reference_element(X[0], X[1], X[2]);
    const MembraneLaw sk{LawKind::skalak, 1.0, 100.0};
    Vec3 x[3], f[3];
    for (int a = 0; a < 3; ++a)
        x[a] = Vec3{-X[a].y, X[a].x, 0.0} + Vec3{3.0, -1.0, 2.0}; // rotated 90 deg, moved
    const double energy = element_forces(sk, ref, x[0], x[1], x[2], f);
    EXPECT_NEAR(energy, 0.0, 1e-13);
    for (const Vec3& v : f)
        EXPECT_LT(norm(v), 1e-12);
}

} // namespace
} // namespace capflow::membrane
