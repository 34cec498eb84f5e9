// Spreading and interpolation: total force and torque conserved, linear fields
// interpolated exactly, and the two operators adjoint (the coupling does no work).
#include "capflow/core/device_buffer.hpp"
#include "capflow/core/launch.hpp"
#include "capflow/ibm/coupling.hpp"
#include "capflow/ibm/force_spreading.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

namespace capflow::ibm {
namespace {

const LatticeGrid grid{20, 18, 16, false};
const Index n_cells = 20 * 18 * 16;
const SliceRect whole = SliceRect::whole(grid.nx, grid.ny);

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
    ForceSpreading<double>(GetParam(), grid)
        .spread(x.data(), f.data(), 200, 0, grid.nz, whole, field.data());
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
    ForceSpreading<double>(GetParam(), grid)
        .spread(x.data(), f.data(), 50, 0, grid.nz, whole, spread.data());
    const std::vector<double> s = spread.to_host();
    double field_power = 0.0;
    for (Index i = 0; i < 3 * n_cells; ++i)
        field_power += u[i] * s[i];
    EXPECT_NEAR(node_power, field_power, 1e-12 * 50);
}

/// The spread of `nodes` in the given node order into a zero field.
template <class Real>
std::vector<Real> spread_in_order(DeltaKind kind, const Nodes& nodes, const std::vector<int>& order,
                                  int z_first, int n_z)
{
    Nodes ordered;
    for (const int i : order) {
        ordered.x.push_back(nodes.x[i]);
        ordered.f.push_back(nodes.f[i]);
    }
    DeviceBuffer<Vec3> x(ordered.x), f(ordered.f);
    DeviceBuffer<Real> field(std::vector<Real>(3 * n_cells, Real(0)));
    ForceSpreading<Real>(kind, grid)
        .spread(x.data(), f.data(), static_cast<Index>(order.size()), z_first, n_z, whole,
                field.data());
    return field.to_host();
}

TEST_P(Coupling, SpreadingIsTheSameBitwiseInAnyNodeOrderAndExactToTheFixedPointUnit)
{
    // Floating-point adds in another order change the last bits (the atomic adds of
    // threads arrive in any order); the fixed-point sums must not. 400 nodes in 4x4x4
    // stencils overlap in many cells. Reference: the sums in long double on the host.
    const Nodes nodes = random_nodes(400);
    std::vector<int> forward(400), backward(400);
    for (int i = 0; i < 400; ++i) {
        forward[i] = i;
        backward[i] = 399 - i;
    }
    const std::vector<double> a = spread_in_order<double>(GetParam(), nodes, forward, 0, grid.nz);
    const std::vector<double> b = spread_in_order<double>(GetParam(), nodes, backward, 0, grid.nz);
    EXPECT_EQ(a, b);
    std::vector<long double> exact(3 * n_cells, 0.0L);
    double bound = 0.0;
    for (int i = 0; i < 400; ++i) {
        bound += std::abs(nodes.f[i].x) + std::abs(nodes.f[i].y) + std::abs(nodes.f[i].z);
        const LatticeGrid g = grid;
        for_stencil(GetParam(), g, nodes.x[i], [&](Index cell, double w) {
            exact[cell] += static_cast<long double>(w * nodes.f[i].x);
            exact[n_cells + cell] += static_cast<long double>(w * nodes.f[i].y);
            exact[2 * n_cells + cell] += static_cast<long double>(w * nodes.f[i].z);
        });
    }
    // Each of at most 400 contributions to a cell is rounded by half a unit, and the unit
    // is at most B 2^-61; the final conversion to double adds one rounding of the sum.
    const double unit = std::ldexp(bound, -61);
    for (Index c = 0; c < 3 * n_cells; ++c) {
        const double e = static_cast<double>(exact[c]);
        ASSERT_LE(std::abs(a[c] - e), 400 * 0.5 * unit + 1.2e-16 * std::abs(e)) << "entry " << c;
    }
}

/// Nodes inside and at the edges of the box: stencils cut by its x and y faces, and
/// through the periodic end in z.
Nodes nodes_to_the_edges()
{
    Nodes nodes = random_nodes(300);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> edge(-0.4, 1.6), z(-2.0, 18.0);
    for (int i = 0; i < 100; ++i) {
        const double e = edge(rng);
        nodes.x.push_back({i % 2 ? e : grid.nx - 1 - e, i % 3 ? 9.0 + e : grid.ny - 1 - e, z(rng)});
        nodes.f.push_back(nodes.f[static_cast<std::size_t>(i)]);
    }
    return nodes;
}

TEST_P(Coupling, ThreadPerStencilCellGivesTheThreadPerNodeResults)
{
    // The layouts visit the same cells with the same weights. Spreading adds integers:
    // bitwise equal fields and lost counts. Interpolation sums 64 terms of size <= 1 in
    // another order: each result within 64 x 2.2e-16 x 1 (1.5e-14) of the other; bound 2e-14.
    const Nodes nodes = nodes_to_the_edges();
    const auto n = static_cast<Index>(nodes.x.size());
    DeviceBuffer<Vec3> x(nodes.x), f(nodes.f);
    for (const auto& [z_first, n_z] : {std::pair{0, grid.nz}, std::pair{3, 7}}) {
        DeviceBuffer<double> a(std::vector<double>(3 * n_cells, 0.0)), b(a.to_host());
        ForceSpreading<double> by_node(GetParam(), grid, CouplingLayout::per_node),
            by_cell(GetParam(), grid, CouplingLayout::per_stencil_cell);
        by_node.spread(x.data(), f.data(), n, z_first, n_z, whole, a.data());
        by_cell.spread(x.data(), f.data(), n, z_first, n_z, whole, b.data());
        EXPECT_EQ(a.to_host(), b.to_host()) << "slices " << z_first << " + " << n_z;
        EXPECT_EQ(by_node.lost_contributions(), by_cell.lost_contributions());
        if (n_z < grid.nz) {
            EXPECT_GT(by_node.lost_contributions(), 0u);
        }
    }
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> value(-1.0, 1.0);
    std::vector<double> u(3 * n_cells);
    for (double& v : u)
        v = value(rng);
    DeviceBuffer<double> field(u);
    std::vector<Vec3> k_host(nodes.x.size());
    for (Vec3& k : k_host)
        k = {0.3 * value(rng), 0.3 * value(rng), 0.3 * value(rng)};
    DeviceBuffer<Vec3> k(k_host), u_node(nodes.x.size()), u_cell(nodes.x.size());
    const auto near = [](const std::vector<Vec3>& p, const std::vector<Vec3>& q, double tol) {
        for (std::size_t i = 0; i < p.size(); ++i)
            ASSERT_LT(norm(p[i] - q[i]), tol) << "node " << i;
    };
    interpolate_velocity(GetParam(), grid, field.data(), x.data(), u_node.data(), n, k.data(), 0.5,
                         CouplingLayout::per_node);
    interpolate_velocity(GetParam(), grid, field.data(), x.data(), u_cell.data(), n, k.data(), 0.5,
                         CouplingLayout::per_stencil_cell);
    near(u_node.to_host(), u_cell.to_host(), 2e-14);
    // The advances move each node by its velocity from where it was read. RK4's update is
    // a sum of four velocities weighted 1/6 .. 1/3 and each stage's position moves by half
    // the last one's error (|k| <= 1 here): 4 x 2e-14 bounds both.
    DeviceBuffer<Vec3> x_node(nodes.x), x_cell(nodes.x);
    interpolate_and_advance(GetParam(), grid, field.data(), x_node.data(), u_node.data(), n,
                            CouplingLayout::per_node);
    interpolate_and_advance(GetParam(), grid, field.data(), x_cell.data(), u_cell.data(), n,
                            CouplingLayout::per_stencil_cell);
    near(u_node.to_host(), u_cell.to_host(), 2e-14);
    near(x_node.to_host(), x_cell.to_host(), 2e-14);
    x_node.copy_from_host(nodes.x);
    x_cell.copy_from_host(nodes.x);
    interpolate_rk4_and_advance(GetParam(), grid, field.data(), x_node.data(), u_node.data(), n,
                                CouplingLayout::per_node);
    interpolate_rk4_and_advance(GetParam(), grid, field.data(), x_cell.data(), u_cell.data(), n,
                                CouplingLayout::per_stencil_cell);
    near(u_node.to_host(), u_cell.to_host(), 2e-14);
    near(x_node.to_host(), x_cell.to_host(), 8e-14);
}

/// x moved by one RK4 step in the fixed field, and u = k1, the way the solver did it
/// before the one-pass kernel: four interpolations in a row, then the update.
void staged_rk4(DeltaKind kind, const DeviceBuffer<double>& field, std::vector<Vec3>& x,
                std::vector<Vec3>& u, CouplingLayout layout)
{
    const auto n = static_cast<Index>(x.size());
    DeviceBuffer<Vec3> xs(x), k1(x.size()), k2(x.size()), k3(x.size()), k4(x.size());
    interpolate_velocity(kind, grid, field.data(), xs.data(), k1.data(), n, nullptr, 0.0, layout);
    interpolate_velocity(kind, grid, field.data(), xs.data(), k2.data(), n, k1.data(), 0.5, layout);
    interpolate_velocity(kind, grid, field.data(), xs.data(), k3.data(), n, k2.data(), 0.5, layout);
    interpolate_velocity(kind, grid, field.data(), xs.data(), k4.data(), n, k3.data(), 1.0, layout);
    // On the device, as the solver's update was (the compiler's fused multiply-adds).
    Vec3 *p = xs.data(), *a = k1.data(), *b = k2.data(), *c = k3.data(), *d = k4.data();
    for_each(n, [=] CAPFLOW_LAMBDA(Index i) {
        p[i] += (1.0 / 6.0) * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]);
    });
    x = xs.to_host();
    u = k1.to_host();
}

TEST_P(Coupling, OnePassRungeKuttaStepIsTheFourStagesBitwise)
{
    // The one-pass kernel only changes when each stage runs, not what it adds: the same
    // positions, velocities and update, so the same bits in both layouts. A field of
    // |u| up to 0.3 moves the trial positions across cell boundaries, where a stage taken
    // from the wrong k would pick other cells and weights.
    const Nodes nodes = nodes_to_the_edges();
    std::vector<double> u(3 * n_cells);
    for (Index c = 0; c < n_cells; ++c) {
        const double s = static_cast<double>(c);
        u[c] = 0.3 * std::sin(0.37 * s);
        u[n_cells + c] = 0.3 * std::cos(0.23 * s);
        u[2 * n_cells + c] = 0.3 * std::sin(0.11 * s + 1.0);
    }
    const DeviceBuffer<double> field(u);
    for (const CouplingLayout layout :
         {CouplingLayout::per_node, CouplingLayout::per_stencil_cell}) {
        std::vector<Vec3> x_staged = nodes.x, u_staged;
        staged_rk4(GetParam(), field, x_staged, u_staged, layout);
        DeviceBuffer<Vec3> x(nodes.x), u_node(nodes.x.size());
        interpolate_rk4_and_advance(GetParam(), grid, field.data(), x.data(), u_node.data(),
                                    static_cast<Index>(nodes.x.size()), layout);
        const std::vector<Vec3> x_one = x.to_host(), u_one = u_node.to_host();
        for (std::size_t i = 0; i < x_one.size(); ++i) {
            ASSERT_EQ(x_one[i].x, x_staged[i].x) << to_string(layout) << ", node " << i;
            ASSERT_EQ(x_one[i].y, x_staged[i].y) << to_string(layout) << ", node " << i;
            ASSERT_EQ(x_one[i].z, x_staged[i].z) << to_string(layout) << ", node " << i;
            ASSERT_EQ(u_one[i].x, u_staged[i].x) << to_string(layout) << ", node " << i;
            ASSERT_EQ(u_one[i].y, u_staged[i].y) << to_string(layout) << ", node " << i;
            ASSERT_EQ(u_one[i].z, u_staged[i].z) << to_string(layout) << ", node " << i;
        }
        EXPECT_GT(norm(x_one[0] - nodes.x[0]), 0.01) << "the field moves the nodes";
    }
}

TEST(CouplingSlices, SpreadingThroughThePeriodicEndClearsTheSlicesOfTheLastSpread)
{
    // Nodes at z in [-3.5, 3.5) reach slices -6 .. 5, i.e. 10 .. 15 and 0 .. 5; moved by
    // +8 they reach slices 2 .. 13. After the second spread, slices 14, 15, 0 and 1 (the
    // first spread's only) must hold no force.
    Nodes nodes = random_nodes(20);
    for (Vec3& p : nodes.x)
        p.z -= 7.5;
    DeviceBuffer<Vec3> x(nodes.x), f(nodes.f);
    DeviceBuffer<float> field(std::vector<float>(3 * n_cells, 0.0f));
    ForceSpreading<float> spreading(DeltaKind::peskin4, grid);
    spreading.spread(x.data(), f.data(), 20, -6, 12, whole, field.data());
    const Index n_slice = grid.nx * grid.ny;
    const auto slice_force = [&](const std::vector<float>& h, Index k) {
        double sum = 0.0;
        for (Index c = k * n_slice; c < (k + 1) * n_slice; ++c)
            sum += std::abs(h[c]) + std::abs(h[n_cells + c]) + std::abs(h[2 * n_cells + c]);
        return sum;
    };
    std::vector<float> h = field.to_host();
    EXPECT_GT(slice_force(h, 15), 0.0);
    EXPECT_GT(slice_force(h, 0), 0.0);
    for (Vec3& p : nodes.x)
        p.z += 8.0;
    x.copy_from_host(nodes.x);
    spreading.spread(x.data(), f.data(), 20, 2, 12, whole, field.data());
    h = field.to_host();
    for (const Index k : {14, 15, 0, 1})
        EXPECT_EQ(slice_force(h, k), 0.0) << "slice " << k;
    EXPECT_GT(slice_force(h, 8), 0.0);
    // Moved by half a cell into the same slices, no clearing pass runs: the field must
    // still be the spread of the new positions alone, as a fresh spreading gives it.
    for (Vec3& p : nodes.x)
        p.z += 0.5;
    x.copy_from_host(nodes.x);
    spreading.spread(x.data(), f.data(), 20, 2, 12, whole, field.data());
    DeviceBuffer<float> fresh(std::vector<float>(3 * n_cells, 0.0f));
    ForceSpreading<float>(DeltaKind::peskin4, grid)
        .spread(x.data(), f.data(), 20, 2, 12, whole, fresh.data());
    EXPECT_EQ(field.to_host(), fresh.to_host());
}

TEST(CouplingSlices, StencilCellsBeyondTheSlicesAddNothingAndAreCounted)
{
    // A node at z = 12.3 spread into slices 2 .. 7: its 4 x 4 x 4 Peskin stencil (slices
    // 11 .. 14) lies wholly outside. Written anyway, its x force would land in the sums
    // of another component or past them; it must leave the field zero and count 64 cells.
    // A node whose coordinates are not finite or absurdly large (a blow-up) has no
    // stencil at all: nothing written, nothing counted, no undefined conversion.
    const std::vector<Vec3> positions{{9.2, 8.7, 12.3},
                                      {std::nan(""), 8.0, 5.0},
                                      {1e300, 8.0, 5.0},
                                      {9.0, 8.0, -std::numeric_limits<double>::infinity()}};
    const std::vector<Vec3> forces(positions.size(), Vec3{1.0, -2.0, 0.5});
    DeviceBuffer<Vec3> x(positions), f(forces);
    DeviceBuffer<double> field(std::vector<double>(3 * n_cells, 0.0));
    ForceSpreading<double> spreading(DeltaKind::peskin4, grid);
    spreading.spread(x.data(), f.data(), 1, 2, 6, whole, field.data());
    EXPECT_EQ(spreading.lost_contributions(), 64u);
    for (const double value : field.to_host())
        ASSERT_EQ(value, 0.0);
    spreading.spread(x.data() + 1, f.data() + 1, 3, 2, 6, whole, field.data());
    EXPECT_EQ(spreading.lost_contributions(), 64u);
    for (const double value : field.to_host())
        ASSERT_EQ(value, 0.0);
}

TEST(CouplingSlices, SpreadingIntoARectangleIsTheSpreadOfTheSlicesThere)
{
    // The random nodes (x in [4, 15), y in [4, 13)) have Peskin stencils in x 3 .. 17,
    // y 3 .. 15: spread into the rectangle x 2 .. 18, y 2 .. 16 of the slices, the field
    // must be the whole slices' spread bitwise (zero outside the rectangle either way).
    Nodes nodes = random_nodes(60);
    DeviceBuffer<Vec3> x(nodes.x), f(nodes.f);
    const SliceRect rect{2, 17, 2, 15};
    DeviceBuffer<double> in_rect(std::vector<double>(3 * n_cells, 0.0));
    DeviceBuffer<double> in_slices(std::vector<double>(3 * n_cells, 0.0));
    ForceSpreading<double> spreading(DeltaKind::peskin4, grid);
    spreading.spread(x.data(), f.data(), 60, 1, 14, rect, in_rect.data());
    ForceSpreading<double>(DeltaKind::peskin4, grid)
        .spread(x.data(), f.data(), 60, 1, 14, whole, in_slices.data());
    EXPECT_EQ(in_rect.to_host(), in_slices.to_host());
    EXPECT_EQ(spreading.lost_contributions(), 0u);
    // Moved by +1.5 in x into the rectangle x 3 .. 19: the cells of x = 2 (the last
    // rectangle's only) must be cleared, and the field be that of a fresh spread.
    for (Vec3& p : nodes.x)
        p.x += 1.5;
    x.copy_from_host(nodes.x);
    spreading.spread(x.data(), f.data(), 60, 1, 14, SliceRect{3, 17, 2, 15}, in_rect.data());
    DeviceBuffer<double> fresh(std::vector<double>(3 * n_cells, 0.0));
    ForceSpreading<double>(DeltaKind::peskin4, grid)
        .spread(x.data(), f.data(), 60, 1, 14, whole, fresh.data());
    EXPECT_EQ(in_rect.to_host(), fresh.to_host());
    EXPECT_EQ(spreading.lost_contributions(), 0u);
}

TEST(CouplingSlices, StencilCellsBeyondTheRectangleAddNothingAndAreCounted)
{
    // A node at (9.2, 8.7, 5.3) has its stencil in x 8 .. 11, y 7 .. 10; the rectangle
    // x 0 .. 9 holds two of its four columns: 32 cells spread, 32 counted, and nothing
    // written beyond x = 9.
    const std::vector<Vec3> positions{{9.2, 8.7, 5.3}};
    const std::vector<Vec3> forces{{1.0, -2.0, 0.5}};
    DeviceBuffer<Vec3> x(positions), f(forces);
    DeviceBuffer<double> field(std::vector<double>(3 * n_cells, 0.0));
    ForceSpreading<double> spreading(DeltaKind::peskin4, grid);
    spreading.spread(x.data(), f.data(), 1, 0, grid.nz, SliceRect{0, 10, 0, grid.ny}, field.data());
    EXPECT_EQ(spreading.lost_contributions(), 32u);
    const std::vector<double> h = field.to_host();
    int written = 0;
    for (Index c = 0; c < n_cells; ++c) {
        if (h[c] == 0.0)
            continue;
        ++written;
        EXPECT_LT(c % grid.nx, 10) << "cell " << c;
    }
    EXPECT_EQ(written, 32);
}

TEST(CouplingSlices, ClearingARegionClearsItsCellsOnly)
{
    DeviceBuffer<float> field(std::vector<float>(3 * n_cells, 1.0f));
    const SliceRect rect{3, 5, 10, 4};             // x 3 .. 7, y 10 .. 13
    clear_region(grid, 15, 2, rect, field.data()); // slices 15, 0
    const std::vector<float> h = field.to_host();
    const Index n_slice = grid.nx * grid.ny;
    for (Index c = 0; c < n_cells; ++c) {
        const Index k = c / n_slice;
        const int xc = static_cast<int>(c % grid.nx), yc = static_cast<int>(c / grid.nx % grid.ny);
        const bool cleared = (k == 15 || k == 0) && rect.contains(xc, yc);
        for (int d = 0; d < 3; ++d)
            ASSERT_EQ(h[d * n_cells + c], cleared ? 0.0f : 1.0f) << "cell " << c;
    }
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
