#pragma once
/// Moments, equilibrium and Guo forcing of D3Q19, lattice units.
///
/// Populations are stored shifted by their rest weight, g_q = f_q - w_q (rho0 = 1),
/// so that fp32 keeps its digits for the small deviations from rest (the same idea
/// as Lehmann's DDF shifting, doi:10.3390/computation10060092). All formulas below
/// take and return shifted values; differences of populations are shift-free.
///
/// Equilibrium:  f_q^eq = w_q rho [1 + 3 c.u + 9/2 (c.u)^2 - 3/2 u^2]
/// Guo source:   S_q = w_q [3 (c_q - u) + 9 (c_q.u) c_q] . F
///               (Guo, Zheng & Shi 2002, doi:10.1103/PhysRevE.65.046308),
/// with the velocity u = (sum_q c_q f_q + F/2) / rho.

#include "capflow/core/config.hpp"
#include "capflow/lbm/d3q19.hpp"

namespace capflow::lbm {

template <class Real>
struct Moments {
    Real density_deviation; ///< rho - 1
    Real ux, uy, uz;        ///< velocity including the half-force correction
};

/// Number of pairs of opposite velocities: (q, q + 1) for q = 2k + 1, k < n_pairs.
inline constexpr int n_pairs = (n_velocities - 1) / 2;

/// A cell's populations by pairs of opposite velocities, with the density deviation and
/// momentum summed from them: g_q + g_(q+1) and g_q - g_(q+1) are what TRT relaxes, and
/// c_q (g_q - g_(q+1)) is the pair's momentum (9 differences instead of 57 products).
template <class Real>
struct PairSums {
    Real sum[n_pairs], difference[n_pairs];
    Real drho, jx, jy, jz;
};

template <class Real>
CAPFLOW_HD inline PairSums<Real> pair_sums(const Real (&g)[n_velocities])
{
    PairSums<Real> p;
    p.drho = g[0];
    p.jx = p.jy = p.jz = Real(0);
    for_velocities<0, n_pairs>([&](auto k) {
        constexpr int pair = decltype(k)::value, q = 2 * pair + 1;
        p.sum[pair] = g[q] + g[q + 1];
        p.difference[pair] = g[q] - g[q + 1];
        p.drho += p.sum[pair];
        if constexpr (cx(q) != 0)
            p.jx += with_sign<cx(q)>(p.difference[pair]);
        if constexpr (cy(q) != 0)
            p.jy += with_sign<cy(q)>(p.difference[pair]);
        if constexpr (cz(q) != 0)
            p.jz += with_sign<cz(q)>(p.difference[pair]);
    });
    return p;
}

/// Density deviation and velocity (with the half-force correction) from the pair sums.
template <class Real>
CAPFLOW_HD inline Moments<Real> moments_of(const PairSums<Real>& p, Real fx, Real fy, Real fz)
{
    const Real inverse_rho = Real(1) / (Real(1) + p.drho);
    return {p.drho, (p.jx + Real(0.5) * fx) * inverse_rho, (p.jy + Real(0.5) * fy) * inverse_rho,
            (p.jz + Real(0.5) * fz) * inverse_rho};
}

/// Density and velocity of shifted populations g with force density (fx, fy, fz).
template <class Real>
CAPFLOW_HD inline Moments<Real> moments_of(const Real (&g)[n_velocities], Real fx, Real fy, Real fz)
{
    return moments_of(pair_sums(g), fx, fy, fz);
}

/// Shifted equilibrium f_q^eq - w_q.
template <class Real>
CAPFLOW_HD inline Real equilibrium_shifted(int q, const Moments<Real>& m)
{
    const Real cu = Real(cx(q)) * m.ux + Real(cy(q)) * m.uy + Real(cz(q)) * m.uz;
    const Real u2 = m.ux * m.ux + m.uy * m.uy + m.uz * m.uz;
    const Real rho = Real(1) + m.density_deviation;
    const Real w = Real(weight(q));
    return w * (m.density_deviation + rho * (Real(3) * cu + Real(4.5) * cu * cu - Real(1.5) * u2));
}

/// Guo forcing term S_q (without the (1 - omega/2) prefactor).
template <class Real>
CAPFLOW_HD inline Real guo_source(int q, const Moments<Real>& m, Real fx, Real fy, Real fz)
{
    const Real cu = Real(cx(q)) * m.ux + Real(cy(q)) * m.uy + Real(cz(q)) * m.uz;
    const Real w = Real(weight(q));
    return w * (Real(3) * ((Real(cx(q)) - m.ux) * fx + (Real(cy(q)) - m.uy) * fy +
                           (Real(cz(q)) - m.uz) * fz) +
                Real(9) * cu * (Real(cx(q)) * fx + Real(cy(q)) * fy + Real(cz(q)) * fz));
}

/// The same two for a velocity known at compile time, from the nonzero components of c_q
/// only (the same values: the dropped terms are products by 0).
template <int q, class Real>
CAPFLOW_HD inline Real equilibrium_shifted(const Moments<Real>& m)
{
    const Real cu = c_dot<q>(m.ux, m.uy, m.uz);
    const Real u2 = m.ux * m.ux + m.uy * m.uy + m.uz * m.uz;
    const Real rho = Real(1) + m.density_deviation;
    const Real w = Real(weight(q));
    return w * (m.density_deviation + rho * (Real(3) * cu + Real(4.5) * cu * cu - Real(1.5) * u2));
}

template <int q, class Real>
CAPFLOW_HD inline Real guo_source(const Moments<Real>& m, Real fx, Real fy, Real fz)
{
    const Real cu = c_dot<q>(m.ux, m.uy, m.uz);
    const Real w = Real(weight(q));
    return w * (Real(3) * ((Real(cx(q)) - m.ux) * fx + (Real(cy(q)) - m.uy) * fy +
                           (Real(cz(q)) - m.uz) * fz) +
                Real(9) * cu * c_dot<q>(fx, fy, fz));
}

} // namespace capflow::lbm
