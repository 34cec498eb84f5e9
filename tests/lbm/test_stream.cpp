// The pull's wall rules against the formulas of half-way bounce-back (Ladd 1994) and of
// Bouzidi, Firdaouss & Lallemand (2001), each evaluated from the post-collision
// populations at their own addresses: the pull takes the values it needs from what it
// has already read, and this checks that every branch finds the right ones.
#include "capflow/lbm/kernels/stream.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace capflow::lbm {
namespace {

// A 3 x 3 x 3 box; the middle cell is a boundary cell whose cut links exercise each
// branch: s < 1/2 with x + c_q in the fluid, s >= 1/2, and a gap under two cells (q and
// its opposite both cut: s < 1/2 falls back to bounce-back, s >= 1/2 reads f*_q(x)).
constexpr int n_side = 3;
constexpr Index middle_node = 1 + n_side * 1, middle_cell = middle_node + n_side * n_side * 1;
const int cut_q[] = {1, 3, 7, 8};
const double cut_fraction[] = {0.3, 0.7, 0.25, 0.6};
const double cut_wall_term[] = {0.011, -0.007, 0.003, 0.005};

struct Fixture {
    LatticeShape shape{n_side, n_side, n_side, false};
    std::vector<std::uint8_t> kind = std::vector<std::uint8_t>(n_side * n_side, 1);
    std::vector<std::uint32_t> mask = std::vector<std::uint32_t>(n_side * n_side, 0);
    std::vector<std::int32_t> offset = std::vector<std::int32_t>(n_side * n_side, 0);
    std::vector<double> fraction{std::begin(cut_fraction), std::end(cut_fraction)};
    std::vector<double> wall_term{std::begin(cut_wall_term), std::end(cut_wall_term)};
    std::vector<double> f;

    Fixture()
    {
        kind[middle_node] = 2;
        for (const int q : cut_q)
            mask[middle_node] |= 1u << q;
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> value(-0.1, 0.1);
        f.resize(static_cast<std::size_t>(n_velocities * shape.n_cells()));
        for (double& v : f)
            v = value(rng);
    }
    LatticeView<double> view(WallRuleKind rule) const
    {
        return {shape,         shape.n_cells(), kind.data(),      mask.data(),
                offset.data(), fraction.data(), wall_term.data(), rule};
    }
    /// f*_q at the middle cell displaced by d c_q.
    double at(int q, int q_of_displacement, int d) const
    {
        const Index cell =
            middle_cell + d * (cx(q_of_displacement) + n_side * cy(q_of_displacement) +
                               n_side * n_side * cz(q_of_displacement));
        return f[static_cast<std::size_t>(q * shape.n_cells() + cell)];
    }
};

/// Index of q among the cut links, -1 if it is not cut.
int link_of(int q)
{
    for (int l = 0; l < 4; ++l)
        if (cut_q[l] == q)
            return l;
    return -1;
}

// The expected values repeat the formulas' operations in the same order, so they agree
// to round-off (1e-15 on values of 0.1: a few ulps of the five operations of a rule).
constexpr double round_off = 1e-15;

TEST(Pull, UncutLinksStreamAndCutLinksBounceBackHalfWay)
{
    const Fixture fx;
    double g[n_velocities];
    pull<BounceBackWall>(fx.f.data(), fx.view(WallRuleKind::bounce_back), middle_cell, g);
    for (int q = 0; q < n_velocities; ++q) {
        const int l = link_of(q);
        // Ladd: f_q(x) = f*_qbar(x) + 6 w_q c_q.u_w; otherwise f_q(x) = f*_q(x - c_q).
        const double expected =
            l < 0 ? fx.at(q, q, -1) : fx.at(opposite(q), q, 0) + cut_wall_term[l];
        EXPECT_NEAR(g[q], expected, round_off) << "q = " << q;
    }
}

TEST(Pull, CutLinksTakeBouzidisInterpolationInEachBranch)
{
    const Fixture fx;
    double g[n_velocities];
    pull<BouzidiWall>(fx.f.data(), fx.view(WallRuleKind::bouzidi), middle_cell, g);
    for (int q = 0; q < n_velocities; ++q) {
        const int l = link_of(q), qb = opposite(q);
        double expected = fx.at(q, q, -1);
        if (l >= 0) {
            const double s = cut_fraction[l], w = cut_wall_term[l];
            const double reflected = fx.at(qb, q, 0);
            if (s < 0.5)
                expected = link_of(qb) >= 0 ? reflected + w
                                            : 2 * s * reflected + (1 - 2 * s) * fx.at(qb, q, 1) + w;
            else
                expected = (reflected + (2 * s - 1) * fx.at(q, q, 0) + w) / (2 * s);
        }
        EXPECT_NEAR(g[q], expected, round_off) << "q = " << q;
    }
    // The run-time rule is the same rule.
    double h[n_velocities];
    pull<RuntimeWallRule>(fx.f.data(), fx.view(WallRuleKind::bouzidi), middle_cell, h);
    for (int q = 0; q < n_velocities; ++q)
        EXPECT_EQ(g[q], h[q]) << "q = " << q;
}

TEST(Pull, TheWallPassBringsInWhatThePullsRulesDoBitwise)
{
    // wall_link_incoming per cut link (both Bouzidi branches, the gap of 7 and 8, with a
    // pending shift) against the pull's own rule; then the pull after the pass reads them.
    Fixture fx;
    LatticeView<double> view = fx.view(WallRuleKind::bouzidi);
    for (int q : {0, 1, 7})
        view.population_shift[q == 0 ? 0 : q == 1 ? 1 : 2] = weight(q) * 2.5e-4;
    std::vector<std::uint32_t> node, velocity;
    for (const int q : cut_q) {
        node.push_back(static_cast<std::uint32_t>(middle_node));
        velocity.push_back(
            static_cast<std::uint32_t>(q | (cx(q) + 1) << 5 | (cy(q) + 1) << 7 | (cz(q) + 1) << 9));
    }
    view.links_per_slice = 4;
    view.link_node = node.data();
    view.link_velocity = velocity.data();
    double g[n_velocities];
    pull<BouzidiWall>(fx.f.data(), view, middle_cell, g);
    std::vector<double> incoming(4 * n_side, -1.0); // 4 links a slice, the middle slice's
    for (Index l = 0; l < 4; ++l) {
        incoming[static_cast<std::size_t>(4 + l)] =
            wall_link_incoming<BouzidiWall>(fx.f.data(), view, 1, l);
        EXPECT_EQ(incoming[static_cast<std::size_t>(4 + l)], g[cut_q[l]]) << "q = " << cut_q[l];
    }
    view.wall_incoming = incoming.data();
    double h[n_velocities];
    pull_after_wall_pass(fx.f.data(), view, middle_cell, locate(fx.shape, middle_cell), h);
    for (int q = 0; q < n_velocities; ++q)
        EXPECT_EQ(h[q], g[q]) << "q = " << q;
}

TEST(Pull, PendingDensityShiftEqualsShiftedPopulationsBitwise)
{
    // A shift read in the pull (Lattice::shift_density) must leave the state where a pass
    // adding w_q delta to every stored population would: same operations, same order.
    Fixture fx;
    const double delta = 3.7e-4;
    LatticeView<double> view = fx.view(WallRuleKind::bouzidi);
    for (int q : {0, 1, 7})
        view.population_shift[q == 0 ? 0 : q == 1 ? 1 : 2] = weight(q) * delta;
    double pending[n_velocities];
    pull<BouzidiWall>(fx.f.data(), view, middle_cell, pending);
    for (int q = 0; q < n_velocities; ++q)
        for (Index c = 0; c < fx.shape.n_cells(); ++c)
            fx.f[static_cast<std::size_t>(q * fx.shape.n_cells() + c)] += weight(q) * delta;
    double stored[n_velocities];
    pull<BouzidiWall>(fx.f.data(), fx.view(WallRuleKind::bouzidi), middle_cell, stored);
    for (int q = 0; q < n_velocities; ++q)
        EXPECT_EQ(pending[q], stored[q]) << "q = " << q;
}

TEST(Pull, WrapsInZAtTheRingsEndsAndAtTheBoxs)
{
    // A rank's box of 6 slices of 3 x 3 whose ring is slices 1 .. 4 (one slab, ghosts 0
    // and 5): the pull at slice 1 takes its up-going populations from slice 4, at slice 4
    // its down-going ones from slice 1; a ghost slice still wraps at the box's ends. The
    // middle node pulls from its own cross-section only: every address stays in the box.
    constexpr Index side = 3, slices = 6, node = 1 + side * 1;
    LatticeShape shape{side, side, slices, false, 1, 4};
    const std::vector<std::uint8_t> kind(side * side, 1);
    const std::vector<std::uint32_t> mask(side * side, 0);
    const std::vector<std::int32_t> offset(side * side, 0);
    const Index n = shape.n_cells();
    std::vector<double> f(static_cast<std::size_t>(n_velocities * n));
    for (Index i = 0; i < n_velocities * n; ++i)
        f[static_cast<std::size_t>(i)] = static_cast<double>(i); // q * n + cell
    const LatticeView<double> view{shape,         n,       kind.data(), mask.data(),
                                   offset.data(), nullptr, nullptr,     WallRuleKind::bounce_back};
    const auto source_slice = [&](Index z, int q) {
        double g[n_velocities];
        pull<BounceBackWall>(f.data(), view, z * side * side + node, g);
        return (static_cast<Index>(g[q]) - q * n) / (side * side);
    };
    const int up = 5, down = 6; // c = (0, 0, +1) and (0, 0, -1)
    EXPECT_EQ(source_slice(1, up), 4);
    EXPECT_EQ(source_slice(4, down), 1);
    EXPECT_EQ(source_slice(2, up), 1);
    EXPECT_EQ(source_slice(3, down), 4);
    EXPECT_EQ(source_slice(0, up), 5);
    EXPECT_EQ(source_slice(5, down), 0);
}

} // namespace
} // namespace capflow::lbm
