#pragma once
/// The D3Q19 velocity set (Qian, d'Humieres & Lallemand 1992, doi:10.1209/0295-5075/17/6/001).
///
/// Ordering: 0 rest; 1-6 the axis directions; 7-18 the face diagonals. Opposite
/// directions are neighbours: q and q+1 for odd q. Speed of sound c_s^2 = 1/3.
/// Accessors are constexpr functions (not arrays) so that device code folds them
/// to constants inside unrolled loops.

#include "capflow/core/config.hpp"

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

} // namespace capflow::lbm
