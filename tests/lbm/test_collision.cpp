// Collision operators: conservation of mass and momentum, the exact momentum change of
// Guo forcing, and relaxation of the stress at the rate that sets the viscosity.
#include "capflow/lbm/kernels/collision.hpp"

#include <gtest/gtest.h>

#include <random>

namespace capflow::lbm {
namespace {

struct Totals {
    double mass = 0.0, jx = 0.0, jy = 0.0, jz = 0.0, pxy = 0.0;
};

Totals totals(const double (&g)[n_velocities])
{
    Totals t;
    for (int q = 0; q < n_velocities; ++q) {
        t.mass += g[q];
        t.jx += cx(q) * g[q];
        t.jy += cy(q) * g[q];
        t.jz += cz(q) * g[q];
        t.pxy += cx(q) * cy(q) * g[q];
    }
    return t;
}

/// Near-equilibrium random populations (shifted): equilibrium plus a random part.
void random_state(std::mt19937& rng, double (&g)[n_velocities])
{
    std::uniform_real_distribution<double> noise(-1e-3, 1e-3);
    const Moments<double> m{0.01, 0.03, -0.02, 0.05};
    for (int q = 0; q < n_velocities; ++q)
        g[q] = equilibrium_shifted(q, m) + noise(rng);
}

template <class Collision>
void check_conservation(CollisionKind kind)
{
    std::mt19937 rng(42);
    const CollisionRates<double> rates = make_collision_rates<double>(kind, 0.73, 3.0 / 16.0);
    const double force[3] = {2e-5, -3e-5, 7e-5};
    for (int trial = 0; trial < 20; ++trial) {
        double g[n_velocities];
        random_state(rng, g);
        const Totals before = totals(g);
        Collision::apply(g, rates, force[0], force[1], force[2]);
        const Totals after = totals(g);
        // Sums of 19 values of order 0.1: round-off is a few 1e-17.
        constexpr double round_off = 1e-15;
        EXPECT_NEAR(after.mass, before.mass, round_off);
        // Guo forcing adds exactly F to the momentum in one step.
        EXPECT_NEAR(after.jx - before.jx, force[0], round_off);
        EXPECT_NEAR(after.jy - before.jy, force[1], round_off);
        EXPECT_NEAR(after.jz - before.jz, force[2], round_off);
    }
}

TEST(Collision, BgkConservesMassAndAddsTheForce)
{
    check_conservation<BgkCollision>(CollisionKind::bgk);
}
TEST(Collision, TrtConservesMassAndAddsTheForce)
{
    check_conservation<TrtCollision>(CollisionKind::trt);
}
TEST(Collision, MrtConservesMassAndAddsTheForce)
{
    check_conservation<MrtCollision>(CollisionKind::mrt);
}

template <class Collision>
double stress_relaxation_factor(CollisionKind kind, double tau)
{
    // Without force, the non-equilibrium shear stress P_xy - P_xy^eq is multiplied by
    // (1 - 1/tau) in every operator (it is the moment that carries the viscosity).
    std::mt19937 rng(7);
    double g[n_velocities];
    random_state(rng, g);
    const CollisionRates<double> rates = make_collision_rates<double>(kind, tau, 3.0 / 16.0);
    const Moments<double> m = moments_of(g, 0.0, 0.0, 0.0);
    double pxy_eq = 0.0;
    for (int q = 0; q < n_velocities; ++q)
        pxy_eq += cx(q) * cy(q) * equilibrium_shifted(q, m);
    const double before = totals(g).pxy - pxy_eq;
    Collision::apply(g, rates, 0.0, 0.0, 0.0);
    return (totals(g).pxy - pxy_eq) / before;
}

TEST(Collision, ShearStressRelaxesAtOneOverTau)
{
    const double tau = 0.87, expected = 1.0 - 1.0 / tau;
    EXPECT_NEAR(stress_relaxation_factor<BgkCollision>(CollisionKind::bgk, tau), expected, 1e-12);
    EXPECT_NEAR(stress_relaxation_factor<TrtCollision>(CollisionKind::trt, tau), expected, 1e-12);
    EXPECT_NEAR(stress_relaxation_factor<MrtCollision>(CollisionKind::mrt, tau), expected, 1e-12);
}

/// TRT written population by population from equilibrium_shifted and guo_source (the
/// textbook form, Ginzburg et al. 2008 with Guo forcing): what the pair update must equal.
void trt_by_population(double (&g)[n_velocities], double wp, double wm, double fx, double fy,
                       double fz)
{
    const Moments<double> m = moments_of(g, fx, fy, fz);
    double out[n_velocities];
    for (int q = 0; q < n_velocities; ++q) {
        const int p = opposite(q);
        const double eq_q = equilibrium_shifted(q, m), eq_p = equilibrium_shifted(p, m);
        const double s_q = guo_source(q, m, fx, fy, fz), s_p = guo_source(p, m, fx, fy, fz);
        const double neq_sym = 0.5 * ((g[q] + g[p]) - (eq_q + eq_p));
        const double neq_anti = 0.5 * ((g[q] - g[p]) - (eq_q - eq_p));
        out[q] = g[q] - wp * neq_sym - wm * neq_anti + (1.0 - 0.5 * wp) * 0.5 * (s_q + s_p) +
                 (1.0 - 0.5 * wm) * 0.5 * (s_q - s_p);
    }
    for (int q = 0; q < n_velocities; ++q)
        g[q] = out[q];
}

TEST(Collision, PairUpdateEqualsThePopulationByPopulationFormulas)
{
    std::mt19937 rng(11);
    for (const double tau : {0.51, 0.8, 5.0}) {
        for (const CollisionKind kind : {CollisionKind::bgk, CollisionKind::trt}) {
            const auto rates = make_collision_rates<double>(kind, tau, 3.0 / 16.0);
            const double wm = kind == CollisionKind::bgk ? rates.omega : rates.omega_minus;
            double a[n_velocities], b[n_velocities];
            random_state(rng, a);
            for (int q = 0; q < n_velocities; ++q)
                b[q] = a[q];
            const double f[3] = {3e-5, -1e-5, 4e-5};
            if (kind == CollisionKind::bgk)
                BgkCollision::apply(a, rates, f[0], f[1], f[2]);
            else
                TrtCollision::apply(a, rates, f[0], f[1], f[2]);
            trt_by_population(b, rates.omega, wm, f[0], f[1], f[2]);
            // The same sums in another order: values of order 0.1 agree to a few ulp.
            for (int q = 0; q < n_velocities; ++q)
                EXPECT_NEAR(a[q], b[q], 1e-16) << "tau " << tau << ", q " << q;
        }
    }
}

/// MRT in its matrix form (d'Humieres et al. 2002, Guo forcing in moment space as Guo &
/// Zheng 2008), from the population-by-population equilibrium and source: m = M g,
/// m* = m - S (m - M f^eq) + (1 - S/2) M S, g* = M^-1 m* = M^T diag(1/|M_k|^2) m*.
void mrt_by_matrix(double (&g)[n_velocities], const CollisionRates<double>& r, double fx, double fy,
                   double fz)
{
    const Moments<double> m = moments_of(g, fx, fy, fz);
    double relaxed[n_moments];
    for (int k = 0; k < n_moments; ++k) {
        double moment = 0.0, equilibrium = 0.0, source = 0.0;
        for (int q = 0; q < n_velocities; ++q) {
            moment += mrt_moment(k, q) * g[q];
            equilibrium += mrt_moment(k, q) * equilibrium_shifted(q, m);
            source += mrt_moment(k, q) * guo_source(q, m, fx, fy, fz);
        }
        relaxed[k] = moment - r.mrt[k] * (moment - equilibrium) + (1.0 - 0.5 * r.mrt[k]) * source;
    }
    for (int q = 0; q < n_velocities; ++q) {
        g[q] = 0.0;
        for (int k = 0; k < n_moments; ++k)
            g[q] += mrt_moment(k, q) * relaxed[k] / mrt_norm2(k);
    }
}

TEST(Collision, MrtOneMomentAtATimeEqualsTheMatrixForm)
{
    std::mt19937 rng(5);
    for (const double tau : {0.51, 0.8, 5.0}) {
        const auto rates = make_collision_rates<double>(CollisionKind::mrt, tau, 3.0 / 16.0);
        double a[n_velocities], b[n_velocities];
        random_state(rng, a);
        for (int q = 0; q < n_velocities; ++q)
            b[q] = a[q];
        const double f[3] = {3e-5, -1e-5, 4e-5};
        MrtCollision::apply(a, rates, f[0], f[1], f[2]);
        mrt_by_matrix(b, rates, f[0], f[1], f[2]);
        // Values below 0.1 through a few dozen roundings in either form: a few 1e-17.
        for (int q = 0; q < n_velocities; ++q)
            EXPECT_NEAR(a[q], b[q], 2e-16) << "tau " << tau << ", q " << q;
    }
}

TEST(Collision, RuntimeChoiceMatchesSpecialised)
{
    std::mt19937 rng(3);
    double a[n_velocities], b[n_velocities];
    random_state(rng, a);
    for (int q = 0; q < n_velocities; ++q)
        b[q] = a[q];
    const auto rates = make_collision_rates<double>(CollisionKind::mrt, 0.9, 0.25);
    MrtCollision::apply(a, rates, 1e-5, 0.0, 2e-5);
    RuntimeCollision::apply(b, rates, 1e-5, 0.0, 2e-5);
    for (int q = 0; q < n_velocities; ++q)
        EXPECT_EQ(a[q], b[q]);
}

} // namespace
} // namespace capflow::lbm
