#pragma once
/// Analysis of a capsule's radial trajectory r*(t*) = r_c/R: the exponential
/// approach to the axis, the focusing time, and the statistics of an off-centre state.

#include <vector>

namespace capflow::analysis {

/// r* = C2 exp(-C1 t*) by least squares of ln r* against t* (the paper's Eq. 3.1).
struct ExponentialFit {
    double c1 = 0.0, c2 = 0.0;
    double rms_log_residual = 0.0; ///< RMS of ln r* - ln(fit)
    int n_points = 0;
    bool valid() const { return n_points >= 3; }
};

/// Fits the samples with t* in [t_begin, t_end] and r* > r_floor (below the floor the
/// centroid is within the lattice's resolution of the axis and ln r* is noise).
ExponentialFit fit_exponential(const std::vector<double>& t, const std::vector<double>& r,
                               double t_begin, double t_end, double r_floor);

/// First t* at which r* <= threshold; negative if never.
double focusing_time(const std::vector<double>& t, const std::vector<double>& r, double threshold);

struct WindowStats {
    double mean = 0.0, standard_deviation = 0.0;
    double dominant_frequency = 0.0; ///< in 1/t*, of r* - mean, by DFT; 0 if flat
    int n_points = 0;
};

/// Mean, standard deviation and dominant frequency of r* over t* >= t_begin (uniform
/// samples assumed for the DFT).
WindowStats window_stats(const std::vector<double>& t, const std::vector<double>& r,
                         double t_begin);

} // namespace capflow::analysis
