// Spreading and interpolation: total force and torque conserved, linear fields
// interpolated exactly, and the two operators adjoint (the coupling does no work).
#include "capflow/core/device_buffer.hpp"
#include "capflow/ibm/coupling.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace capflow::ibm {
namespace {

const LatticeGrid grid{20, 18, 16, false};
const Index n_cells = 20 * 18 * 16;

struct Nodes {
    std::vector<Vec3> x, f;
};

Nodes random_nodes(int n)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> px(4.0, 15.0), py(4.0, 13.0), pz(4.0, 11.0),
        force(-1.0, 1.0);
    Nodes nodes;
    for (int i = 0; i < n; ++i) {
        nodes.x.push_back({px(rng), py(rng), pz(rng)});
        nodes.f.push_back({force(rng), force(rng), force(rng)});
    }
    return nodes;
}

class Coupling : public ::testing::TestWithParam<DeltaKind> {};

TEST_P(Coupling, SpreadingConservesForceAndTorque)
{
    // Partition of unity gives the force, zero first moment the torque: exact up to
    // the round-off of ~64 x 200 additions (bound 1e-12 relative).
    const Nodes nodes = random_nodes(200);
    DeviceBuffer<Vec3> x(nodes.x), f(nodes.f);
    DeviceBuffer<double> field(std::vector<double>(3 * n_cells, 0.0));
    spread_forces(GetParam(), grid, x.data(), f.data(), 200, field.data());
    const std::vector<double> h = field.to_host();
    Vec3 total, torque, total_nodes, torque_nodes;
    for (Index c = 0; c < n_cells; ++c) {
        const Vec3 p{static_cast<double>(c % grid.nx), static_cast<double>(c / grid.nx % grid.ny),
                     static_cast<double>(c / (grid.nx * grid.ny))};
        const Vec3 fc{h[c], h[n_cells + c], h[2 * n_cells + c]};
        total += fc;
        torque += cross(p, fc);
    }
    for (int i = 0; i < 200; ++i) {
        total_nodes += nodes.f[i];
        torque_nodes += cross(nodes.x[i], nodes.f[i]);
    }
    EXPECT_LT(norm(total - total_nodes), 1e-12 * 200);
    EXPECT_LT(norm(torque - torque_nodes), 1e-12 * 200 * 20);
}

TEST_P(Coupling, InterpolationIsExactForLinearFieldsAndAdjointToSpreading)
{
    // u = b + A x is reproduced exactly by kernels with zero first moment (round-off
    // bound 1e-12); and sum_nodes U.F = sum_cells u.f for any u (same weights).
    std::vector<double> u(3 * n_cells);
    for (Index c = 0; c < n_cells; ++c) {
        const double px = c % grid.nx, py = c / grid.nx % grid.ny, pz = c / (grid.nx * grid.ny);
        u[c] = 0.1 + 0.01 * px - 0.02 * py;
        u[n_cells + c] = -0.05 + 0.03 * pz;
        u[2 * n_cells + c] = 0.02 * px + 0.01 * py - 0.004 * pz;
    }
    const Nodes nodes = random_nodes(50);
    DeviceBuffer<Vec3> x(nodes.x), f(nodes.f), un(50);
    DeviceBuffer<double> field(u);
    interpolate_velocity(GetParam(), grid, field.data(), x.data(), un.data(), 50);
    const std::vector<Vec3> got = un.to_host();
    double node_power = 0.0;
    for (int i = 0; i < 50; ++i) {
        const Vec3& p = nodes.x[i];
        EXPECT_NEAR(got[i].x, 0.1 + 0.01 * p.x - 0.02 * p.y, 1e-12);
        EXPECT_NEAR(got[i].y, -0.05 + 0.03 * p.z, 1e-12);
        EXPECT_NEAR(got[i].z, 0.02 * p.x + 0.01 * p.y - 0.004 * p.z, 1e-12);
        node_power += dot(got[i], nodes.f[i]);
    }
    DeviceBuffer<double> spread(std::vector<double>(3 * n_cells, 0.0));
    spread_forces(GetParam(), grid, x.data(), f.data(), 50, spread.data());
    const std::vector<double> s = spread.to_host();
    double field_power = 0.0;
    for (Index i = 0; i < 3 * n_cells; ++i)
        field_power += u[i] * s[i];
    EXPECT_NEAR(node_power, field_power, 1e-12 * 50);
}

TEST(CouplingSlices, ClearWrapsThroughThePeriodicEnd)
{
    DeviceBuffer<float> field(std::vector<float>(3 * n_cells, 1.0f));
    clear_slices(grid, 14, 4, field.data()); // slices 14, 15, 0, 1
    const std::vector<float> h = field.to_host();
    const Index n_slice = grid.nx * grid.ny;
    for (Index c = 0; c < n_cells; ++c) {
        const Index k = c / n_slice;
        const bool cleared = k == 14 || k == 15 || k == 0 || k == 1;
        for (int d = 0; d < 3; ++d)
            ASSERT_EQ(h[d * n_cells + c], cleared ? 0.0f : 1.0f) << "cell " << c;
    }
}

INSTANTIATE_TEST_SUITE_P(Kernels, Coupling,
                         ::testing::Values(DeltaKind::peskin4, DeltaKind::roma3,
                                           DeltaKind::linear2));

} // namespace
} // namespace capflow::ibm
