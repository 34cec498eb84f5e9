#pragma once
/// Dihedral-angle bending between the two triangles of a hinge (Li, Dao, Lim & Suresh
/// 2005): E = k_b (1 - cos(theta - theta0)), theta the angle between the outward
/// normals, theta0 its value in the reference shape (the spontaneous angle). For a
/// fine mesh this tends to the Helfrich energy with kappa = (sqrt(3)/2) k_b
/// (Gompper & Kroll 1996).
///
/// The gradient of theta with respect to the four nodes is that of Bridson, Marino &
/// Fedkiw (2003): with e = x_b - x_a, N1 = e x (x_c - x_a), N2 = (x_a - x_b) x (x_d - x_b),
///   dtheta/dx_c = |e| N1/|N1|^2,  dtheta/dx_d = |e| N2/|N2|^2,
///   dtheta/dx_a = (x_c - x_b).e/|e| N1/|N1|^2 + (x_d - x_b).e/|e| N2/|N2|^2,
///   dtheta/dx_b = -(x_c - x_a).e/|e| N1/|N1|^2 - (x_d - x_a).e/|e| N2/|N2|^2,
/// with theta signed so that it grows when c or d moves along its triangle's normal.

#include "capflow/core/vec3.hpp"

#include <cmath>

namespace capflow::membrane {

/// Signed dihedral angle of the hinge (a, b, c, d); zero when flat.
CAPFLOW_HD inline double dihedral_angle(const Vec3& xa, const Vec3& xb, const Vec3& xc,
                                        const Vec3& xd)
{
    const Vec3 e = xb - xa;
    const Vec3 n1 = cross(e, xc - xa), n2 = cross(xa - xb, xd - xb);
    const double sine = dot(cross(n2, n1), e) / norm(e);
    const double cosine = dot(n1, n2);
    return std::atan2(sine, cosine);
}

/// Forces f[0..3] on a, b, c, d of the hinge; returns its energy.
CAPFLOW_HD inline double hinge_forces(double bending_modulus, double theta0, const Vec3& xa,
                                      const Vec3& xb, const Vec3& xc, const Vec3& xd, Vec3 f[4])
{
    const Vec3 e = xb - xa;
    const double le = norm(e);
    const Vec3 n1 = cross(e, xc - xa), n2 = cross(xa - xb, xd - xb);
    const Vec3 m1 = (1.0 / dot(n1, n1)) * n1, m2 = (1.0 / dot(n2, n2)) * n2;
    const double theta = std::atan2(dot(cross(n2, n1), e) / le, dot(n1, n2));
    const double de_dtheta = bending_modulus * std::sin(theta - theta0);
    const Vec3 grad_c = le * m1, grad_d = le * m2;
    const Vec3 grad_a = (dot(xc - xb, e) / le) * m1 + (dot(xd - xb, e) / le) * m2;
    const Vec3 grad_b = -((dot(xc - xa, e) / le) * m1 + (dot(xd - xa, e) / le) * m2);
    f[0] = -de_dtheta * grad_a;
    f[1] = -de_dtheta * grad_b;
    f[2] = -de_dtheta * grad_c;
    f[3] = -de_dtheta * grad_d;
    return bending_modulus * (1.0 - std::cos(theta - theta0));
}

} // namespace capflow::membrane
