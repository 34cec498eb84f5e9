#include "capflow/analysis/exact_flow.hpp"

#include "capflow/analysis/bessel.hpp"
#include "capflow/core/error.hpp"

#include <array>
#include <cmath>
#include <complex>
#include <numbers>

namespace capflow::analysis {

using geometry::Shape;
using cplx = std::complex<double>;

namespace {

const cplx i_unit(0.0, 1.0);

/// cosh(k x)/cosh(k b) for 0 <= |x| <= b without overflow.
double cosh_ratio(double k, double x, double b)
{
    const double ax = std::abs(x);
    return std::exp(k * (ax - b)) * (1.0 + std::exp(-2.0 * k * ax)) /
           (1.0 + std::exp(-2.0 * k * b));
}

/// Steady duct velocity over F/nu at (x, y); |y| < a, |x| < b.
double duct_steady(double a, double b, double x, double y)
{
    double sum = 0.0;
    for (int n = 0; n < 400; ++n) {
        const double k = 2.0 * n + 1.0;
        const double kk = k * std::numbers::pi / (2.0 * a);
        const double term =
            (n % 2 == 0 ? 1.0 : -1.0) * cosh_ratio(kk, x, b) * std::cos(kk * y) / (k * k * k);
        sum += term;
        if (std::abs(term) < 1e-17 * std::abs(sum) && n > 4)
            break;
    }
    return 0.5 * (a * a - y * y) -
           16.0 * a * a / (std::numbers::pi * std::numbers::pi * std::numbers::pi) * sum;
}

/// Steady duct flow rate over F/nu (White, eq. 3-48).
double duct_steady_flow_rate(double a, double b)
{
    double sum = 0.0;
    for (int n = 0; n < 400; ++n) {
        const double k = 2.0 * n + 1.0;
        sum += std::tanh(k * std::numbers::pi * b / (2.0 * a)) / std::pow(k, 5);
    }
    return 4.0 * b * a * a * a / 3.0 *
           (1.0 - 192.0 * a / (std::pow(std::numbers::pi, 5) * b) * sum);
}

} // namespace

std::optional<ExactFlow> ExactFlow::make(const geometry::Channel& channel, double viscosity,
                                         const Drive& drive)
{
    const bool pulsatile = drive.amplitude != 0.0 && drive.omega > 0.0;
    if (channel.shape == Shape::duct && pulsatile)
        return std::nullopt;
    ExactFlow flow(channel, viscosity, drive);
    if (pulsatile && flow.womersley() > bessel_series_limit)
        return std::nullopt;
    return flow;
}

double ExactFlow::womersley() const
{
    return m_channel.half_width * std::sqrt(m_drive.omega / m_viscosity);
}

double ExactFlow::velocity(double x, double y, double t) const
{
    const double nu = m_viscosity, F0 = m_drive.force0, H = m_channel.half_width;
    const bool pulsatile = m_drive.amplitude != 0.0 && m_drive.omega > 0.0;
    const cplx phase = std::exp(i_unit * (m_drive.omega * t));
    const double oscillation_scale = pulsatile ? m_drive.amplitude * F0 / m_drive.omega : 0.0;
    switch (m_channel.shape) {
    case Shape::tube: {
        const double r = std::sqrt(x * x + y * y);
        double u = F0 * H * H / (4.0 * nu) * (1.0 - r * r / (H * H));
        if (pulsatile) {
            const cplx k = std::pow(i_unit, 1.5) * std::sqrt(m_drive.omega / nu);
            const cplx shape = 1.0 - bessel_j0(k * r) / bessel_j0(k * H);
            u += std::real(-oscillation_scale * shape * phase);
        }
        return u;
    }
    case Shape::plates: {
        const double upper = m_channel.upper_wall_velocity, lower = m_channel.lower_wall_velocity;
        double u = F0 * H * H / (2.0 * nu) * (1.0 - y * y / (H * H)) + 0.5 * (upper + lower) +
                   0.5 * (upper - lower) * y / H;
        if (pulsatile) {
            const cplx kappa = std::sqrt(i_unit) * std::sqrt(m_drive.omega / nu);
            const cplx shape = 1.0 - std::cosh(kappa * y) / std::cosh(kappa * H);
            u += std::real(-oscillation_scale * shape * phase);
        }
        return u;
    }
    default:
        return F0 / nu * duct_steady(H, m_channel.half_width_x, x, y);
    }
}

double ExactFlow::steady_flow_rate() const
{
    const double nu = m_viscosity, F0 = m_drive.force0, H = m_channel.half_width;
    switch (m_channel.shape) {
    case Shape::tube:
        return std::numbers::pi * H * H * F0 * H * H / (8.0 * nu);
    case Shape::plates:
        return m_channel.nx * (2.0 * H * F0 * H * H / (3.0 * nu) +
                               H * (m_channel.upper_wall_velocity + m_channel.lower_wall_velocity));
    default:
        return F0 / nu * duct_steady_flow_rate(H, m_channel.half_width_x);
    }
}

double ExactFlow::flow_rate(double t) const
{
    double q = steady_flow_rate();
    if (!(m_drive.amplitude != 0.0 && m_drive.omega > 0.0))
        return q;
    const double nu = m_viscosity, H = m_channel.half_width;
    const cplx phase = std::exp(i_unit * (m_drive.omega * t));
    const double scale = m_drive.amplitude * m_drive.force0 / m_drive.omega;
    if (m_channel.shape == Shape::tube) {
        const cplx kR = std::pow(i_unit, 1.5) * std::sqrt(m_drive.omega / nu) * H;
        const cplx mean = 1.0 - 2.0 * bessel_j1(kR) / (kR * bessel_j0(kR));
        q += std::real(-scale * std::numbers::pi * H * H * mean * phase);
    } else {
        const cplx kH = std::sqrt(i_unit) * std::sqrt(m_drive.omega / nu) * H;
        const cplx mean = 1.0 - std::tanh(kH) / kH;
        q += std::real(-scale * 2.0 * H * m_channel.nx * mean * phase);
    }
    return q;
}

Harmonic first_harmonic(const double* t, const double* y, int n, double omega)
{
    // Least squares of y ~ c0 + b sin(omega t) + c cos(omega t): normal equations 3x3.
    std::array<std::array<double, 4>, 3> a{};
    for (int k = 0; k < n; ++k) {
        const double basis[3] = {1.0, std::sin(omega * t[k]), std::cos(omega * t[k])};
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c)
                a[r][c] += basis[r] * basis[c];
            a[r][3] += basis[r] * y[k];
        }
    }
    for (int p = 0; p < 3; ++p) {
        int pivot = p;
        for (int r = p + 1; r < 3; ++r)
            if (std::abs(a[r][p]) > std::abs(a[pivot][p]))
                pivot = r;
        std::swap(a[p], a[pivot]);
        if (std::abs(a[p][p]) < 1e-300)
            throw Error("first_harmonic: samples do not resolve the period");
        for (int r = 0; r < 3; ++r)
            if (r != p) {
                const double factor = a[r][p] / a[p][p];
                for (int c = p; c < 4; ++c)
                    a[r][c] -= factor * a[p][c];
            }
    }
    const double b = a[1][3] / a[1][1], c = a[2][3] / a[2][2];
    return {std::hypot(b, c), std::atan2(c, b)};
}

} // namespace capflow::analysis
