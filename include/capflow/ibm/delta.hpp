#pragma once
/// Regularised delta functions of the immersed boundary method, in lattice units
/// (h = 1); the 3-D kernel is the product phi(dx) phi(dy) phi(dz).
///   peskin4: Peskin (2002) 4-point, support |r| < 2; sum phi = 1, sum r phi = 0,
///            sum phi^2 = 3/8 for every shift.
///   roma3:   Roma, Peskin & Berger (1999) 3-point, |r| < 1.5; sum phi = 1, sum r phi = 0.
///   linear2: hat function 1 - |r|, |r| < 1 (trilinear interpolation).

#include "capflow/core/config.hpp"

#include <cmath>

namespace capflow::ibm {

enum class DeltaKind : int { peskin4 = 0, roma3 = 1, linear2 = 2 };

/// Half-width of the support in cells.
CAPFLOW_HD inline double delta_half_width(DeltaKind kind)
{
    return kind == DeltaKind::peskin4 ? 2.0 : kind == DeltaKind::roma3 ? 1.5 : 1.0;
}

CAPFLOW_HD inline double delta_weight(DeltaKind kind, double r)
{
    const double a = std::fabs(r);
    switch (kind) {
    case DeltaKind::peskin4:
        if (a < 1.0)
            return 0.125 * (3.0 - 2.0 * a + std::sqrt(1.0 + 4.0 * a - 4.0 * a * a));
        if (a < 2.0)
            return 0.125 * (5.0 - 2.0 * a - std::sqrt(-7.0 + 12.0 * a - 4.0 * a * a));
        return 0.0;
    case DeltaKind::roma3:
        if (a < 0.5)
            return (1.0 + std::sqrt(1.0 - 3.0 * a * a)) / 3.0;
        if (a < 1.5)
            return (5.0 - 3.0 * a - std::sqrt(1.0 - 3.0 * (1.0 - a) * (1.0 - a))) / 6.0;
        return 0.0;
    default:
        return a < 1.0 ? 1.0 - a : 0.0;
    }
}

/// The cells whose weight can be non-zero for a point at coordinate x (cell centres at
/// integer coordinates): first index and count (at most 4). A coordinate that is not
/// finite or beyond any lattice (a blown-up node, caught by the run's watch) gets no
/// cells: its conversion to int would be undefined.
struct DeltaStencil {
    int first;
    int count;
};

CAPFLOW_HD inline DeltaStencil delta_stencil(DeltaKind kind, double x)
{
    if (!(std::fabs(x) < 1e9))
        return {0, 0};
    const double w = delta_half_width(kind);
    const int first = static_cast<int>(std::floor(x - w)) + 1;
    const int last = static_cast<int>(std::ceil(x + w)) - 1;
    return {first, last - first + 1};
}

} // namespace capflow::ibm
