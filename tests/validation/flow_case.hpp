#pragma once
// Helpers of the validation tests: a scene from its text, stepping to a steady state.
#include "capflow/app/fluid_simulation.hpp"
#include "capflow/io/scene.hpp"

#include <cmath>
#include <string>

namespace capflow::validation {

/// Steps until the flow rate changes by less than tolerance (relative) over `window`
/// steps, or max_steps; returns the last sample.
template <class Real>
app::FlowSample run_to_steady(app::FluidSimulation<Real>& sim, double tolerance, long window = 500,
                              long max_steps = 400000)
{
    app::FlowSample last = sim.sample();
    while (sim.step() < max_steps) {
        for (long s = 0; s < window; ++s)
            sim.advance();
        const app::FlowSample next = sim.sample();
        const bool steady =
            std::abs(next.flow_rate - last.flow_rate) < tolerance * std::abs(next.flow_rate);
        last = next;
        if (steady)
            break;
    }
    return last;
}

/// Least-squares slope of log(error) against log(resolution): the order is -slope.
inline double convergence_order(const double* resolution, const double* error, int n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int k = 0; k < n; ++k) {
        const double x = std::log(resolution[k]), y = std::log(error[k]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    return -(n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// Steps n_steps and returns the sample there: for flows whose steady state is reached
/// after a known number of viscous times (a residual test would see the periodic mass
/// correction of Bouzidi walls, which moves the flow rate by ~1e-7 every 64 steps).
template <class Real>
app::FlowSample run_for(app::FluidSimulation<Real>& sim, long n_steps)
{
    while (sim.step() < n_steps)
        sim.advance();
    return sim.sample();
}

} // namespace capflow::validation
