#pragma once
/// Collision operators with Guo forcing, lattice units, on shifted populations.
///
/// BGK:  f* = f - omega (f - f^eq) + (1 - omega/2) S
/// TRT:  symmetric and antisymmetric parts relaxed with omega+ = omega and omega-,
///       linked by the magic parameter Lambda = (1/omega+ - 1/2)(1/omega- - 1/2)
///       (Ginzburg, Verhaeghe & d'Humieres 2008, doi:10.4208/cicp.2008.v3.p427);
///       Lambda = 3/16 puts the half-way bounce-back wall exactly for Poiseuille flow.
/// MRT:  m* = m - s (m - m^eq) + (1 - s/2) M S in the basis of mrt_basis.hpp
///       (d'Humieres et al. 2002; forcing as Guo & Zheng 2008 for MRT).
/// Each operator is a policy with apply(g, rates, fx, fy, fz) that overwrites g
/// with the post-collision shifted populations and returns the moments.

#include "capflow/core/config.hpp"
#include "capflow/lbm/d3q19.hpp"
#include "capflow/lbm/kernels/equilibrium.hpp"
#include "capflow/lbm/kernels/mrt_basis.hpp"

namespace capflow::lbm {

enum class CollisionKind : int { bgk = 0, trt = 1, mrt = 2 };

/// Relaxation rates of every operator, set once from tau (and Lambda) at setup.
template <class Real>
struct CollisionRates {
    Real omega = 1;       ///< 1/tau: sets the shear viscosity nu = (tau - 1/2)/3
    Real omega_minus = 1; ///< TRT antisymmetric rate
    Real mrt[n_moments]{};
    CollisionKind kind = CollisionKind::bgk; ///< read only by RuntimeCollision
};

/// Two-relaxation-time update of shifted populations g by pairs of opposite velocities:
/// the pair's symmetric part relaxes at omega_plus, its antisymmetric part at
/// omega_minus (BGK: the two equal), each with its part of the Guo source. For the pair
/// (q, p = opposite of q), with cu = c_q.u, cf = c_q.F:
///   equilibrium  (f_q^eq + f_p^eq)/2 - w = w [drho + rho (9/2 cu^2 - 3/2 u^2)],
///                (f_q^eq - f_p^eq)/2 = 3 w rho cu;
///   Guo source   (S_q + S_p)/2 = w (9 cu cf - 3 u.F),  (S_q - S_p)/2 = 3 w cf:
/// the formulas of equilibrium.hpp split by parity, from the nonzero components of c_q
/// only (about 240 floating-point operations a cell instead of ~780).
template <class Real>
CAPFLOW_HD inline Moments<Real> relax_by_pairs(Real (&g)[n_velocities], Real omega_plus,
                                               Real omega_minus, Real fx, Real fy, Real fz)
{
    const PairSums<Real> p = pair_sums(g);
    const Moments<Real> m = moments_of(p, fx, fy, fz);
    const Real ux = m.ux, uy = m.uy, uz = m.uz, drho = m.density_deviation;
    const Real rho = Real(1) + drho;
    const Real u2 = ux * ux + uy * uy + uz * uz;
    const Real uf3 = Real(3) * (ux * fx + uy * fy + uz * fz);
    const Real sp = Real(1) - Real(0.5) * omega_plus, sm = Real(1) - Real(0.5) * omega_minus;
    // Rest population: equilibrium w0 (drho - 3/2 rho u^2), source -3 w0 u.F.
    const Real w0 = Real(weight(0));
    g[0] += omega_plus * (w0 * (drho - Real(1.5) * rho * u2) - g[0]) - sp * w0 * uf3;
    const Real base = drho - Real(1.5) * rho * u2;
    for_velocities<0, n_pairs>([&](auto k) {
        constexpr int pair = decltype(k)::value, q = 2 * pair + 1;
        const Real w = Real(weight(q));
        const Real cu = c_dot<q>(ux, uy, uz), cf = c_dot<q>(fx, fy, fz);
        const Real eq_sym = w * (base + Real(4.5) * rho * cu * cu);
        const Real eq_anti = Real(3) * w * rho * cu;
        const Real src_sym = w * (Real(9) * cu * cf - uf3);
        const Real src_anti = Real(3) * w * cf;
        const Real half_sum = Real(0.5) * p.sum[pair];
        const Real half_difference = Real(0.5) * p.difference[pair];
        const Real sym = half_sum + sp * src_sym - omega_plus * (half_sum - eq_sym);
        const Real anti =
            half_difference + sm * src_anti - omega_minus * (half_difference - eq_anti);
        g[q] = sym + anti;
        g[q + 1] = sym - anti;
    });
    return m;
}

/// BGK, the single-rate special case of the pair update.
struct BgkCollision {
    template <class Real>
    CAPFLOW_HD static Moments<Real> apply(Real (&g)[n_velocities], const CollisionRates<Real>& r,
                                          Real fx, Real fy, Real fz)
    {
        return relax_by_pairs(g, r.omega, r.omega, fx, fy, fz);
    }
};

struct TrtCollision {
    template <class Real>
    CAPFLOW_HD static Moments<Real> apply(Real (&g)[n_velocities], const CollisionRates<Real>& r,
                                          Real fx, Real fy, Real fz)
    {
        return relax_by_pairs(g, r.omega, r.omega_minus, fx, fy, fz);
    }
};

/// c x for an integer constant c, without the product where c is 1 or -1 (exact).
template <int c, class Real>
CAPFLOW_HD constexpr Real times(Real x)
{
    if constexpr (c == 1)
        return x;
    else if constexpr (c == -1)
        return -x;
    else
        return Real(c) * x;
}

/// MRT in the orthogonal basis of mrt_basis.hpp, one moment at a time and in place: for
/// each row k, m_k = M_k g, then g += M_k^T [-s_k (m_k - m_k^eq) + (1 - s_k/2) m_k^S] /
/// |M_k|^2. The rows are orthogonal (integer entries, exact), so a row's change leaves
/// every other row's moment of g as it was: the result is m* = M g - S (M g - m^eq) + (1 -
/// S/2) M S mapped back, to round-off, with only g held. The equilibrium and source
/// moments m^eq = M f^eq and m^S = M S are polynomials of (drho, u, F) whose coefficients
/// are moments of the weights (mrt_weight_moment), summed at compile time, and the
/// products with the basis skip its zero entries.
struct MrtCollision {
    template <class Real>
    CAPFLOW_HD static Moments<Real> apply(Real (&g)[n_velocities], const CollisionRates<Real>& r,
                                          Real fx, Real fy, Real fz)
    {
        const Moments<Real> m = moments_of(g, fx, fy, fz);
        const Real u[3] = {m.ux, m.uy, m.uz}, force[3] = {fx, fy, fz};
        const Real drho = m.density_deviation, rho = Real(1) + drho;
        const Real u2 = m.ux * m.ux + m.uy * m.uy + m.uz * m.uz;
        const Real uf = m.ux * fx + m.uy * fy + m.uz * fz;
        for_velocities<0, n_moments>([&](auto kk) {
            constexpr int k = decltype(kk)::value;
            Real moment = 0;
            for_velocities<0, n_velocities>([&](auto qq) {
                constexpr int q = decltype(qq)::value, entry = mrt_moment(k, q);
                if constexpr (entry != 0)
                    moment += times<entry>(g[q]);
            });
            // f^eq_q - w_q = w_q [drho + rho (3 c.u + 9/2 (c.u)^2 - 3/2 u^2)] and
            // S_q = w_q [3 (c - u).F + 9 (c.u)(c.F)], each summed against row k.
            Real equilibrium = 0, source = 0;
            constexpr int w0 = mrt_weight_moment(k);
            if constexpr (w0 != 0) {
                equilibrium += Real(w0 / 36.0) * (drho - Real(1.5) * rho * u2);
                source -= Real(3.0 * w0 / 36.0) * uf;
            }
            for_velocities<0, 3>([&](auto aa) {
                constexpr int a = decltype(aa)::value, w1 = mrt_weight_moment(k, a);
                if constexpr (w1 != 0) {
                    equilibrium += Real(3.0 * w1 / 36.0) * rho * u[a];
                    source += Real(3.0 * w1 / 36.0) * force[a];
                }
                for_velocities<0, 3>([&](auto bb) {
                    constexpr int b = decltype(bb)::value, w2 = mrt_weight_moment(k, a, b);
                    if constexpr (w2 != 0) {
                        equilibrium += Real(4.5 * w2 / 36.0) * rho * u[a] * u[b];
                        source += Real(9.0 * w2 / 36.0) * u[a] * force[b];
                    }
                });
            });
            const Real s = r.mrt[k];
            const Real change = (s * (equilibrium - moment) + (Real(1) - Real(0.5) * s) * source) *
                                Real(1.0 / mrt_norm2(k));
            for_velocities<0, n_velocities>([&](auto qq) {
                constexpr int q = decltype(qq)::value, entry = mrt_moment(k, q);
                if constexpr (entry != 0)
                    g[q] += times<entry>(change);
            });
        });
        return m;
    }
};

/// Chooses the operator per cell from rates.kind: the "carries every option" kernel
/// used to show what the specialised kernels save (docs/performance.md).
struct RuntimeCollision {
    template <class Real>
    CAPFLOW_HD static Moments<Real> apply(Real (&g)[n_velocities], const CollisionRates<Real>& r,
                                          Real fx, Real fy, Real fz)
    {
        switch (r.kind) {
        case CollisionKind::bgk:
            return BgkCollision::apply(g, r, fx, fy, fz);
        case CollisionKind::trt:
            return TrtCollision::apply(g, r, fx, fy, fz);
        default:
            return MrtCollision::apply(g, r, fx, fy, fz);
        }
    }
};

/// Rates for tau and the TRT magic parameter; MRT ghost rates after d'Humieres et al.
/// 2002 (s_e = 1.19, s_eps = s_pi = 1.4) with the energy-flux rates s_q = s_m set by
/// the same magic relation as TRT, so that bounce-back walls sit where TRT puts them.
template <class Real>
CollisionRates<Real> make_collision_rates(CollisionKind kind, double tau, double magic)
{
    CollisionRates<Real> r;
    r.kind = kind;
    const double omega = 1.0 / tau;
    const double tau_minus = 0.5 + magic / (tau - 0.5);
    r.omega = static_cast<Real>(omega);
    r.omega_minus = static_cast<Real>(1.0 / tau_minus);
    const double s_odd = 1.0 / tau_minus;
    const double s[n_moments] = {1.0, 1.19,  1.4, 1.0,   s_odd, 1.0,   s_odd, 1.0,   s_odd, omega,
                                 1.4, omega, 1.4, omega, omega, omega, s_odd, s_odd, s_odd};
    for (int k = 0; k < n_moments; ++k)
        r.mrt[k] = static_cast<Real>(s[k]);
    return r;
}

} // namespace capflow::lbm
