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

struct BgkCollision {
    template <class Real>
    CAPFLOW_HD static Moments<Real> apply(Real (&g)[n_velocities], const CollisionRates<Real>& r,
                                          Real fx, Real fy, Real fz)
    {
        const Moments<Real> m = moments_of(g, fx, fy, fz);
        const Real omega = r.omega;
        const Real source_factor = Real(1) - Real(0.5) * omega;
        CAPFLOW_UNROLL
        for (int q = 0; q < n_velocities; ++q)
            g[q] += omega * (equilibrium_shifted(q, m) - g[q]) +
                    source_factor * guo_source(q, m, fx, fy, fz);
        return m;
    }
};

struct TrtCollision {
    template <class Real>
    CAPFLOW_HD static Moments<Real> apply(Real (&g)[n_velocities], const CollisionRates<Real>& r,
                                          Real fx, Real fy, Real fz)
    {
        const Moments<Real> m = moments_of(g, fx, fy, fz);
        const Real wp = r.omega, wm = r.omega_minus;
        const Real sp = Real(1) - Real(0.5) * wp, sm = Real(1) - Real(0.5) * wm;
        g[0] += wp * (equilibrium_shifted(0, m) - g[0]) + sp * guo_source(0, m, fx, fy, fz);
        CAPFLOW_UNROLL
        for (int q = 1; q < n_velocities; q += 2) {
            const int p = q + 1; // opposite of q
            const Real eq_q = equilibrium_shifted(q, m), eq_p = equilibrium_shifted(p, m);
            const Real s_q = guo_source(q, m, fx, fy, fz), s_p = guo_source(p, m, fx, fy, fz);
            const Real neq_sym = Real(0.5) * ((g[q] + g[p]) - (eq_q + eq_p));
            const Real neq_anti = Real(0.5) * ((g[q] - g[p]) - (eq_q - eq_p));
            const Real src_sym = Real(0.5) * (s_q + s_p), src_anti = Real(0.5) * (s_q - s_p);
            const Real d_sym = -wp * neq_sym + sp * src_sym;
            const Real d_anti = -wm * neq_anti + sm * src_anti;
            g[q] += d_sym + d_anti;
            g[p] += d_sym - d_anti;
        }
        return m;
    }
};

struct MrtCollision {
    template <class Real>
    CAPFLOW_HD static Moments<Real> apply(Real (&g)[n_velocities], const CollisionRates<Real>& r,
                                          Real fx, Real fy, Real fz)
    {
        const Moments<Real> m = moments_of(g, fx, fy, fz);
        Real neq[n_velocities], source[n_velocities];
        CAPFLOW_UNROLL
        for (int q = 0; q < n_velocities; ++q) {
            neq[q] = g[q] - equilibrium_shifted(q, m);
            source[q] = guo_source(q, m, fx, fy, fz);
        }
        Real change[n_moments];
        CAPFLOW_UNROLL
        for (int k = 0; k < n_moments; ++k) {
            Real m_neq = 0, m_source = 0;
            CAPFLOW_UNROLL
            for (int q = 0; q < n_velocities; ++q) {
                m_neq += Real(mrt_moment(k, q)) * neq[q];
                m_source += Real(mrt_moment(k, q)) * source[q];
            }
            const Real s = r.mrt[k];
            change[k] = (-s * m_neq + (Real(1) - Real(0.5) * s) * m_source) / Real(mrt_norm2(k));
        }
        CAPFLOW_UNROLL
        for (int q = 0; q < n_velocities; ++q) {
            Real delta = 0;
            CAPFLOW_UNROLL
            for (int k = 0; k < n_moments; ++k)
                delta += Real(mrt_moment(k, q)) * change[k];
            g[q] += delta;
        }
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
