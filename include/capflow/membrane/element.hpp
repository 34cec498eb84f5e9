#pragma once
/// Linear triangular membrane element (Charrier, Shrivastava & Wu 1989; Walter,
/// Salsac, Barthes-Biesel, Le Tallec 2010): the displacement is linear over the
/// triangle, so the in-plane deformation is uniform. With the reference triangle laid
/// in its own plane (coordinates X1, X2) and shape functions N_a, the tangent vectors
/// of the deformed triangle are g_k = sum_a x_a dN_a/dX_k and the right Cauchy-Green
/// tensor is C_kl = g_k . g_l: I1 = tr C - 2, I2 = det C - 1. The nodal forces follow
/// from the virtual work, F_a = -A0 dw/dx_a = -A0 (w1 dI1/dx_a + w2 dI2/dx_a) with
///   dI1/dx_a = 2 sum_k b_ak g_k,   dI2/dx_a = 2 det C sum_kl (C^-1)_kl b_ak g_l.

#include "capflow/core/vec3.hpp"
#include "capflow/membrane/constitutive.hpp"

#include <cmath>

namespace capflow::membrane {

/// The reference state of one triangle: shape-function gradients b[a][k] = dN_a/dX_k
/// in the triangle's own plane, and its reference area.
struct ReferenceElement {
    double b[3][2];
    double area;
};

/// Reference data of the triangle (x0, x1, x2): X1 along x0->x1, X2 in the plane.
inline ReferenceElement make_reference_element(const Vec3& x0, const Vec3& x1, const Vec3& x2)
{
    const Vec3 e01 = x1 - x0, e02 = x2 - x0;
    const double l = norm(e01);
    const Vec3 n = cross(e01, e02);
    const double twice_area = norm(n);
    const Vec3 t1 = (1.0 / l) * e01;
    const Vec3 t2 = cross((1.0 / twice_area) * n, t1);
    // Local coordinates: node 0 at (0, 0), node 1 at (l, 0), node 2 at (p, q).
    const double p = dot(e02, t1), q = dot(e02, t2);
    ReferenceElement r;
    r.area = 0.5 * twice_area;
    // dN_a/dX = (y_b - y_c, x_c - x_b) / (2A) for (a, b, c) cyclic.
    r.b[0][0] = (0.0 - q) / twice_area;
    r.b[0][1] = (p - l) / twice_area;
    r.b[1][0] = (q - 0.0) / twice_area;
    r.b[1][1] = (0.0 - p) / twice_area;
    r.b[2][0] = 0.0;
    r.b[2][1] = (l - 0.0) / twice_area;
    return r;
}

/// The in-plane strain of a deformed element.
struct ElementStrain {
    Vec3 g[2]; ///< deformed tangent vectors
    double c11, c12, c22;
    double i1, i2;
    double eta1, eta2; ///< principal stretches, eta1 >= eta2
};

CAPFLOW_HD inline ElementStrain element_strain(const ReferenceElement& r, const Vec3& x0,
                                               const Vec3& x1, const Vec3& x2)
{
    ElementStrain s;
    for (int k = 0; k < 2; ++k)
        s.g[k] = r.b[0][k] * x0 + r.b[1][k] * x1 + r.b[2][k] * x2;
    s.c11 = dot(s.g[0], s.g[0]);
    s.c12 = dot(s.g[0], s.g[1]);
    s.c22 = dot(s.g[1], s.g[1]);
    const double trace = s.c11 + s.c22, det = s.c11 * s.c22 - s.c12 * s.c12;
    s.i1 = trace - 2.0;
    s.i2 = det - 1.0;
    // Eigenvalues of C are eta^2.
    const double half_gap = std::sqrt(fmax(0.25 * trace * trace - det, 0.0));
    s.eta1 = std::sqrt(0.5 * trace + half_gap);
    s.eta2 = std::sqrt(fmax(0.5 * trace - half_gap, 0.0));
    return s;
}

/// Forces on the three nodes of the element (f[a], force units), and its energy.
CAPFLOW_HD inline double element_forces(const MembraneLaw& law, const ReferenceElement& r,
                                        const Vec3& x0, const Vec3& x1, const Vec3& x2, Vec3 f[3])
{
    const ElementStrain s = element_strain(r, x0, x1, x2);
    const EnergyDerivatives w = energy_derivatives(law, s.i1, s.i2);
    // det C * C^-1 = [[c22, -c12], [-c12, c11]].
    const double a11 = s.c22, a12 = -s.c12, a22 = s.c11;
    for (int a = 0; a < 3; ++a) {
        const double b1 = r.b[a][0], b2 = r.b[a][1];
        const Vec3 d_i1 = 2.0 * (b1 * s.g[0] + b2 * s.g[1]);
        const Vec3 d_i2 = 2.0 * ((b1 * a11 + b2 * a12) * s.g[0] + (b1 * a12 + b2 * a22) * s.g[1]);
        f[a] = -r.area * (w.d_i1 * d_i1 + w.d_i2 * d_i2);
    }
    return r.area * strain_energy_density(law, s.i1, s.i2);
}

} // namespace capflow::membrane
