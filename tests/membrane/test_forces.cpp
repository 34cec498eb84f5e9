// The assembled membrane forces: minus the gradient of the total energy, and the
// static pressure-radius relation of an inflated sphere.
#include "capflow/core/device_buffer.hpp"
#include "capflow/core/error.hpp"
#include "capflow/membrane/membrane.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace capflow::membrane {
namespace {

std::vector<Vec3> forces_at(Membrane& m, const std::vector<Vec3>& x)
{
    DeviceBuffer<Vec3> xd(x), fd(x.size());
    m.compute_forces(xd.data(), fd.data());
    return fd.to_host();
}

double energy_at(const Membrane& m, const std::vector<Vec3>& x)
{
    DeviceBuffer<Vec3> xd(x);
    return m.energy(xd.data()).total();
}

/// Largest |F + dE/dx| over all node components, relative to the largest |F|, with
/// dE/dx by central differences.
double gradient_mismatch(const MembraneParameters& p)
{
    const TriangleMesh reference = icosphere(2, 1.0);
    Membrane m(reference, p);
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> noise(-0.08, 0.08);
    std::vector<Vec3> x = reference.nodes;
    for (Vec3& v : x)
        v = 1.1 * v + Vec3{noise(rng), noise(rng), noise(rng)};
    const std::vector<Vec3> f = forces_at(m, x);
    double worst = 0.0, scale = 0.0;
    const double h = 1e-6;
    for (int i = 0; i < m.n_nodes(); ++i) {
        scale = std::max(scale, norm(f[i]));
        for (int c = 0; c < 3; ++c) {
            std::vector<Vec3> plus = x, minus = x;
            double* pp = &plus[i].x;
            double* pm = &minus[i].x;
            pp[c] += h;
            pm[c] -= h;
            const double derivative = (energy_at(m, plus) - energy_at(m, minus)) / (2.0 * h);
            const double fc = c == 0 ? f[i].x : c == 1 ? f[i].y : f[i].z;
            worst = std::max(worst, std::abs(fc + derivative));
        }
    }
    return worst / scale;
}

TEST(MembraneForces, AreMinusTheEnergyGradient)
{
    // Central differences with h = 1e-6 on energies of order 1: truncation
    // ~h^2 E''' ~ 1e-12 and round-off ~1e-16 E / h ~ 1e-10, so a correct gradient
    // matches to ~1e-9 of the largest force; 1e-7 leaves margin, while a wrong sign,
    // factor or missing term is off by order 1.
    MembraneParameters skalak{{LawKind::skalak, 1.0, 10.0}, 0.05, 4.0};
    MembraneParameters neo_hookean{{LawKind::neo_hookean, 1.0, 0.0}, 0.05, 4.0};
    EXPECT_LT(gradient_mismatch(skalak), 1e-7);
    EXPECT_LT(gradient_mismatch(neo_hookean), 1e-7);
    MembraneParameters bending_only{{LawKind::neo_hookean, 0.0, 0.0}, 0.3, 0.0};
    EXPECT_LT(gradient_mismatch(bending_only), 1e-7);
}

TEST(MembraneForces, TotalForceAndTorqueVanish)
{
    // Internal forces of a free membrane: no net force or torque (to round-off).
    MembraneParameters p{{LawKind::skalak, 1.0, 100.0}, 0.05, 10.0};
    const TriangleMesh reference = icosphere(3, 1.0);
    Membrane m(reference, p);
    std::vector<Vec3> x = reference.nodes;
    for (Vec3& v : x)
        v = Vec3{1.3 * v.x, 0.9 * v.y, v.z + 0.2 * v.x * v.x};
    const std::vector<Vec3> f = forces_at(m, x);
    Vec3 total, torque;
    double scale = 0.0;
    for (int i = 0; i < m.n_nodes(); ++i) {
        total += f[i];
        torque += cross(x[i], f[i]);
        scale = std::max(scale, norm(f[i]));
    }
    EXPECT_LT(norm(total), 1e-11 * scale * m.n_nodes());
    EXPECT_LT(norm(torque), 1e-11 * scale * m.n_nodes());
}

/// Pressure that holds the sphere inflated by eta: the virtual work of a uniform
/// dilation, p dV = dW, gives p = -sum F_i . x_i / (3 V).
double inflation_pressure(const MembraneLaw& law, int level, double eta)
{
    const TriangleMesh reference = icosphere(level, 1.0);
    Membrane m(reference, MembraneParameters{law, 0.0, 0.0});
    std::vector<Vec3> x = reference.nodes;
    for (Vec3& v : x)
        v *= eta;
    const std::vector<Vec3> f = forces_at(m, x);
    double work = 0.0;
    for (int i = 0; i < m.n_nodes(); ++i)
        work -= dot(f[i], x[i]);
    return work / (3.0 * enclosed_volume(x, reference));
}

/// Relative volume error of x after `projections` volume projections.
double volume_error_after(Membrane& m, const std::vector<Vec3>& x, int projections)
{
    DeviceBuffer<Vec3> xd(x);
    for (int p = 0; p < projections; ++p)
        m.project_volume(xd.data());
    return std::abs(m.volume(xd.data()) / m.reference_volume() - 1.0);
}

TEST(VolumeProjection, ConvergesQuadraticallyWhereTheCapsuleSitsOnTheLattice)
{
    // A level-3 sphere of radius 8 cells, randomly deformed and inflated by 0.6 % in
    // volume, at the lattice position of the paper's capsule (z ~ 300). One Newton step
    // along dV/dx leaves a residual of second order: for a sphere e1 = e0^2 / 3, so
    // e0^2 bounds it with a factor 3 for the deformation (measured: 8.5e-3, 2.4e-5,
    // 1.8e-10). The third step reaches the round-off of the volume diagnostic, which
    // sums triple products of absolute coordinates (~300^3 each; measured 5e-14).
    const TriangleMesh reference = icosphere(3, 8.0);
    MembraneParameters p;
    Membrane m(reference, p);
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> noise(-0.2, 0.2);
    std::vector<Vec3> x = reference.nodes;
    for (Vec3& v : x)
        v = 1.002 * v + Vec3{noise(rng), noise(rng), noise(rng)} + Vec3{40.5, 39.5, 300.25};
    const double e0 = volume_error_after(m, x, 0);
    ASSERT_GT(e0, 1e-3);
    const double e1 = volume_error_after(m, x, 1);
    EXPECT_LT(e1, e0 * e0);
    EXPECT_LT(volume_error_after(m, x, 2), e1 * e1);
    EXPECT_LT(volume_error_after(m, x, 3), 1e-12);
}

TEST(MembraneForces, InflatedSphereFollowsLaplace)
{
    // Laplace: p = 2 tau(eta, eta) / (eta a0). A uniform dilation is a uniform strain,
    // exact for linear elements, so what remains is the polyhedron's area-to-volume
    // ratio against the sphere's: second order and the same for every law and stretch.
    // Measured: 1.55e-2, 3.88e-3, 9.68e-4, 2.42e-4 at levels 2-5 (ratio 4.00). Bounds:
    // 1.2e-3 at level 4, and a level-3/level-4 ratio in [3.8, 4.2] (second order).
    const MembraneLaw laws[] = {{LawKind::skalak, 1.0, 100.0},
                                {LawKind::skalak, 1.0, 1.0},
                                {LawKind::neo_hookean, 1.0, 0.0}};
    for (const MembraneLaw& law : laws)
        for (const double eta : {1.02, 1.1, 1.4}) {
            if (law.kind == LawKind::skalak && law.skalak_c > 10.0 && eta > 1.1)
                continue; // C = 100 at 40 % stretch: tensions of 1e3 Gs, no capsule goes there
            const double exact = 2.0 * principal_tension(law, eta, eta) / eta;
            const double e3 = std::abs(inflation_pressure(law, 3, eta) / exact - 1.0);
            const double e4 = std::abs(inflation_pressure(law, 4, eta) / exact - 1.0);
            EXPECT_LT(e4, 1.2e-3) << "law " << static_cast<int>(law.kind) << " eta " << eta;
            EXPECT_NEAR(e3 / e4, 4.0, 0.2)
                << "law " << static_cast<int>(law.kind) << " eta " << eta;
        }
}

/// A bipyramid over a regular `n`-gon: its two apexes are corners of n triangles each.
TriangleMesh bipyramid(int n)
{
    TriangleMesh mesh;
    mesh.nodes.push_back({0.0, 0.0, 1.0});
    mesh.nodes.push_back({0.0, 0.0, -1.0});
    for (int i = 0; i < n; ++i) {
        const double phi = 2.0 * std::numbers::pi * i / n;
        mesh.nodes.push_back({std::cos(phi), std::sin(phi), 0.0});
    }
    for (int i = 0; i < n; ++i) {
        const int a = 2 + i, b = 2 + (i + 1) % n;
        mesh.triangles.push_back({a, b, 0}); // counter-clockwise seen from outside
        mesh.triangles.push_back({b, a, 1});
    }
    return mesh;
}

TEST(MembraneTables, ANodeOfMoreTrianglesThanTheTablesHoldIsRefused)
{
    // The gathers read fixed-width node tables (max_node_triangles, max_node_hinges): a
    // mesh beyond them must stop at setup, not drop a node's triangles.
    const MembraneParameters p{{LawKind::skalak, 1.0, 10.0}, 0.05, 0.0};
    const TriangleMesh fits = bipyramid(max_node_triangles);
    ASSERT_GT(enclosed_volume(fits.nodes, fits), 0.0); // oriented outwards
    EXPECT_NO_THROW(Membrane(fits, p));
    EXPECT_THROW(Membrane(bipyramid(max_node_triangles + 1), p), Error);
}

} // namespace
} // namespace capflow::membrane
