#pragma once
/// The D3Q19 velocity set (Qian, d'Humieres & Lallemand 1992, doi:10.1209/0295-5075/17/6/001).
///
/// Ordering: 0 rest; 1-6 the axis directions; 7-18 the face diagonals. Opposite
/// directions are neighbours: q and q+1 for odd q. Speed of sound c_s^2 = 1/3.
/// Accessors are constexpr functions (not arrays) so that device code folds them
/// to constants inside unrolled loops.

#include "capflow/core/config.hpp"

#include <type_traits>

namespace capflow::lbm {

inline constexpr int n_velocities = 19;
inline constexpr double cs2 = 1.0 / 3.0;

CAPFLOW_HD constexpr int cx(int q)
{
    constexpr int c[n_velocities] = {0, 1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0};
    return c[q];
}
CAPFLOW_HD constexpr int cy(int q)
{
    constexpr int c[n_velocities] = {0, 0, 0, 1, -1, 0, 0, 1, -1, -1, 1, 0, 0, 0, 0, 1, -1, 1, -1};
    return c[q];
}
CAPFLOW_HD constexpr int cz(int q)
{
    constexpr int c[n_velocities] = {0, 0, 0, 0, 0, 1, -1, 0, 0, 0, 0, 1, -1, -1, 1, 1, -1, -1, 1};
    return c[q];
}
/// Lattice weights: 1/3 rest, 1/18 axis, 1/36 diagonal.
CAPFLOW_HD constexpr double weight(int q)
{
    return q == 0 ? 1.0 / 3.0 : (q <= 6 ? 1.0 / 18.0 : 1.0 / 36.0);
}
CAPFLOW_HD constexpr int opposite(int q)
{
    return q == 0 ? 0 : (q % 2 == 1 ? q + 1 : q - 1);
}

/// f(std::integral_constant<int, q>{}) for q = first, ..., last - 1: a loop over
/// velocities whose components are constants in each call on every compiler (a plain
/// loop is unrolled and folded by nvcc, not always by the host compiler).
template <int first, int last, class F>
CAPFLOW_HD constexpr void for_velocities(F&& f)
{
    if constexpr (first < last) {
        f(std::integral_constant<int, first>{});
        for_velocities<first + 1, last>(f);
    }
}

/// v with the sign of the velocity component c (+1 or -1).
template <int c, class Real>
CAPFLOW_HD constexpr Real with_sign(Real v)
{
    static_assert(c == 1 || c == -1);
    if constexpr (c > 0)
        return v;
    else
        return -v;
}

/// c_q . (x, y, z) from the nonzero components of c_q only: no multiplications by 0 or
/// 1, which IEEE arithmetic does not let a compiler drop (0 * x is not 0 for every x).
template <int q, class Real>
CAPFLOW_HD constexpr Real c_dot(Real x, Real y, Real z)
{
    constexpr int a = cx(q), b = cy(q), c = cz(q);
    if constexpr (a != 0 && b != 0)
        return with_sign<a>(x) + with_sign<b>(y);
    else if constexpr (a != 0 && c != 0)
        return with_sign<a>(x) + with_sign<c>(z);
    else if constexpr (b != 0 && c != 0)
        return with_sign<b>(y) + with_sign<c>(z);
    else if constexpr (a != 0)
        return with_sign<a>(x);
    else if constexpr (b != 0)
        return with_sign<b>(y);
    else if constexpr (c != 0)
        return with_sign<c>(z);
    else
        return Real(0);
}

} // namespace capflow::lbm
