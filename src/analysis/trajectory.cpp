#include "capflow/analysis/trajectory.hpp"

#include <cmath>
#include <complex>
#include <numbers>

namespace capflow::analysis {

ExponentialFit fit_exponential(const std::vector<double>& t, const std::vector<double>& r,
                               double t_begin, double t_end, double r_floor)
{
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] < t_begin || t[i] > t_end || !(r[i] > r_floor))
            continue;
        const double y = std::log(r[i]);
        n += 1;
        sx += t[i];
        sy += y;
        sxx += t[i] * t[i];
        sxy += t[i] * y;
    }
    ExponentialFit fit;
    fit.n_points = static_cast<int>(n);
    if (n < 3 || n * sxx - sx * sx <= 0.0)
        return fit;
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double intercept = (sy - slope * sx) / n;
    fit.c1 = -slope;
    fit.c2 = std::exp(intercept);
    double residual2 = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] < t_begin || t[i] > t_end || !(r[i] > r_floor))
            continue;
        const double d = std::log(r[i]) - (intercept + slope * t[i]);
        residual2 += d * d;
    }
    fit.rms_log_residual = std::sqrt(residual2 / n);
    return fit;
}

double focusing_time(const std::vector<double>& t, const std::vector<double>& r, double threshold)
{
    for (std::size_t i = 0; i < t.size(); ++i)
        if (r[i] <= threshold)
            return t[i];
    return -1.0;
}

WindowStats window_stats(const std::vector<double>& t, const std::vector<double>& r, double t_begin)
{
    WindowStats s;
    std::vector<double> tw, rw;
    for (std::size_t i = 0; i < t.size(); ++i)
        if (t[i] >= t_begin) {
            tw.push_back(t[i]);
            rw.push_back(r[i]);
        }
    s.n_points = static_cast<int>(rw.size());
    if (rw.size() < 2)
        return s;
    for (const double v : rw)
        s.mean += v;
    s.mean /= static_cast<double>(rw.size());
    double var = 0.0;
    for (const double v : rw)
        var += (v - s.mean) * (v - s.mean);
    s.standard_deviation = std::sqrt(var / static_cast<double>(rw.size()));
    // DFT of the fluctuation; the largest non-zero harmonic below Nyquist.
    const std::size_t n = rw.size();
    const double span = (tw.back() - tw.front()) * static_cast<double>(n) / (n - 1.0);
    double best = 0.0;
    for (std::size_t k = 1; k <= n / 2; ++k) {
        std::complex<double> sum = 0.0;
        for (std::size_t j = 0; j < n; ++j)
            sum += (rw[j] - s.mean) *
                   std::polar(1.0, -2.0 * std::numbers::pi * static_cast<double>(k * j) /
                                       static_cast<double>(n));
        if (std::abs(sum) > best) {
            best = std::abs(sum);
            s.dominant_frequency = static_cast<double>(k) / span;
        }
    }
    return s;
}

} // namespace capflow::analysis
