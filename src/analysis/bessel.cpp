#include "capflow/analysis/bessel.hpp"

#include "capflow/core/error.hpp"

#include <cmath>

namespace capflow::analysis {

namespace {

std::complex<double> bessel_series(std::complex<double> z, int order)
{
    if (std::abs(z) > bessel_series_limit)
        throw Error("bessel: |z| = " + std::to_string(std::abs(z)) +
                    " is beyond the series' accurate range");
    const std::complex<double> half = 0.5 * z;
    const std::complex<double> half2 = half * half;
    std::complex<double> term = order == 0 ? std::complex<double>(1.0) : half;
    std::complex<double> sum = term;
    for (int m = 1; m < 500; ++m) {
        term *= -half2 / (static_cast<double>(m) * static_cast<double>(m + order));
        const std::complex<double> next = sum + term;
        if (next == sum)
            break;
        sum = next;
    }
    return sum;
}

} // namespace

std::complex<double> bessel_j0(std::complex<double> z)
{
    return bessel_series(z, 0);
}
std::complex<double> bessel_j1(std::complex<double> z)
{
    return bessel_series(z, 1);
}

} // namespace capflow::analysis
