#pragma once
/// The orthogonal moment basis of D3Q19 MRT (d'Humieres, Ginzburg, Krafczyk,
/// Lallemand & Luo 2002, doi:10.1098/rsta.2001.1955, eq. (2.3)): rows are
/// polynomials of the velocity c evaluated on the 19 directions.
///   0 rho   1 e   2 eps   3 jx   4 qx   5 jy   6 qy   7 jz   8 qz
///   9 3pxx  10 3pixx  11 pww  12 piww  13 pxy  14 pyz  15 pxz  16 mx  17 my  18 mz
/// Rows are mutually orthogonal, so M^-1 = M^T diag(1/|row_k|^2).

#include "capflow/core/config.hpp"
#include "capflow/lbm/d3q19.hpp"

namespace capflow::lbm {

inline constexpr int n_moments = 19;

CAPFLOW_HD constexpr int mrt_moment(int k, int q)
{
    const int x = cx(q), y = cy(q), z = cz(q);
    const int c2 = x * x + y * y + z * z;
    switch (k) {
    case 0:
        return 1;
    case 1:
        return 19 * c2 - 30;
    case 2:
        return (21 * c2 * c2 - 53 * c2 + 24) / 2;
    case 3:
        return x;
    case 4:
        return (5 * c2 - 9) * x;
    case 5:
        return y;
    case 6:
        return (5 * c2 - 9) * y;
    case 7:
        return z;
    case 8:
        return (5 * c2 - 9) * z;
    case 9:
        return 3 * x * x - c2;
    case 10:
        return (3 * c2 - 5) * (3 * x * x - c2);
    case 11:
        return y * y - z * z;
    case 12:
        return (3 * c2 - 5) * (y * y - z * z);
    case 13:
        return x * y;
    case 14:
        return y * z;
    case 15:
        return x * z;
    case 16:
        return (y * y - z * z) * x;
    case 17:
        return (z * z - x * x) * y;
    default:
        return (x * x - y * y) * z;
    }
}

/// |row_k|^2 = sum_q M_kq^2, tabulated so that device code sees constants.
CAPFLOW_HD constexpr int mrt_norm2(int k)
{
    constexpr int norm2[n_moments] = {19, 2394, 252, 10, 40, 10, 40, 10, 40, 36,
                                      72, 12,   24,  4,  4,  4,  8,  8,  8};
    return norm2[k];
}

/// 36 sum_q M_kq w_q c_qa c_qb, an integer (36 w_q is 12, 2 or 1); a or b = -1 leaves that
/// factor out. The MRT equilibrium and Guo source moments are sums of these times
/// rho, u and F (collision.hpp), so they are taken without the 19 populations' values.
CAPFLOW_HD constexpr int mrt_weight_moment(int k, int a = -1, int b = -1)
{
    const auto component = [](int q, int axis) {
        return axis < 0 ? 1 : axis == 0 ? cx(q) : axis == 1 ? cy(q) : cz(q);
    };
    int sum = 0;
    for (int q = 0; q < n_velocities; ++q) {
        const int w36 = q == 0 ? 12 : q <= 6 ? 2 : 1;
        sum += mrt_moment(k, q) * w36 * component(q, a) * component(q, b);
    }
    return sum;
}

namespace detail {
constexpr bool mrt_norms_match_rows()
{
    for (int k = 0; k < n_moments; ++k) {
        int sum = 0;
        for (int q = 0; q < n_velocities; ++q)
            sum += mrt_moment(k, q) * mrt_moment(k, q);
        if (sum != mrt_norm2(k))
            return false;
    }
    return true;
}
static_assert(mrt_norms_match_rows(), "tabulated MRT row norms disagree with the basis");
} // namespace detail

} // namespace capflow::lbm
