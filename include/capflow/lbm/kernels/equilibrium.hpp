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

/// Density and velocity of shifted populations g with force density (fx, fy, fz).
template <class Real>
CAPFLOW_HD inline Moments<Real> moments_of(const Real (&g)[n_velocities], Real fx, Real fy, Real fz)
{
    Real drho = 0, jx = 0, jy = 0, jz = 0;
    CAPFLOW_UNROLL
    for (int q = 0; q < n_velocities; ++q) {
        drho += g[q];
        jx += Real(cx(q)) * g[q];
        jy += Real(cy(q)) * g[q];
        jz += Real(cz(q)) * g[q];
    }
    const Real inverse_rho = Real(1) / (Real(1) + drho);
    return {drho, (jx + Real(0.5) * fx) * inverse_rho, (jy + Real(0.5) * fy) * inverse_rho,
            (jz + Real(0.5) * fz) * inverse_rho};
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

} // namespace capflow::lbm
