#pragma once
/// Bessel functions J0 and J1 of complex argument by their power series
///   J_n(z) = sum_m (-1)^m (z/2)^(2m+n) / (m! (m+n)!),
/// summed until the terms stop changing the sum. For the Womersley argument
/// z = alpha i^(3/2) the terms do not cancel badly (|J0| grows like e^(alpha/sqrt 2)):
/// relative accuracy about 1e-14 at alpha = 20 and 1e-12 at alpha = 30, the bound
/// that womersley_limit enforces.

#include <complex>

namespace capflow::analysis {

/// Largest |z| for which the series keeps 1e-12 relative accuracy.
inline constexpr double bessel_series_limit = 30.0;

std::complex<double> bessel_j0(std::complex<double> z);
std::complex<double> bessel_j1(std::complex<double> z);

} // namespace capflow::analysis
