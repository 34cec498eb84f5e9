#pragma once
/// Exact solutions of the fluid alone, in lattice units, for the drive
/// F(t) = F0 (1 + A sin(omega t)) (force density along z, F0 = -dp0/dz) and, for
/// the plates, walls moving along z.
///
/// Tube (Womersley 1955, doi:10.1113/jphysiol.1955.sp005276; Uchida 1956):
///   u = F0 R^2/(4 nu) (1 - r^2/R^2) + Re[ -(A F0/omega)(1 - J0(k r)/J0(k R)) e^{i omega t} ],
///   k = i^{3/2} sqrt(omega/nu), Womersley number alpha = R sqrt(omega/nu).
/// Plates |y| < H: the same with cosh(kappa y)/cosh(kappa H), kappa = i^{1/2} sqrt(omega/nu),
///   the steady part F0 H^2/(2 nu)(1 - y^2/H^2), plus the Couette profile of the walls.
/// Rectangular duct: the steady series solution (White, Viscous Fluid Flow, 3-48);
///   no exact solution for a pulsatile duct here.

#include "capflow/geometry/channel.hpp"

#include <optional>

namespace capflow::analysis {

struct Drive {
    double force0 = 0.0;    ///< F0 (lattice force density)
    double amplitude = 0.0; ///< A
    double omega = 0.0;     ///< angular frequency (rad per step)
};

class ExactFlow {
public:
    /// The exact solution for this channel and drive, or nothing where none is known.
    static std::optional<ExactFlow> make(const geometry::Channel& channel, double viscosity,
                                         const Drive& drive);

    /// u_z at the position (x, y) from the axis at time t (steps).
    double velocity(double x, double y, double t) const;
    /// Flow rate through the exact cross-section (plates: per unit width times nx).
    double flow_rate(double t) const;
    /// Flow rate of the steady part alone (the normalisation of timeseries.csv).
    double steady_flow_rate() const;
    /// Womersley number alpha = H sqrt(omega/nu).
    double womersley() const;

private:
    ExactFlow(const geometry::Channel& channel, double viscosity, const Drive& drive)
        : m_channel(channel), m_viscosity(viscosity), m_drive(drive)
    {
    }
    geometry::Channel m_channel;
    double m_viscosity;
    Drive m_drive;
};

/// Amplitude and phase (radians) of the first Fourier mode at omega of samples
/// y(t_i) over whole periods: y ~ a0 + amplitude sin(omega t + phase).
struct Harmonic {
    double amplitude = 0.0;
    double phase = 0.0;
};
Harmonic first_harmonic(const double* t, const double* y, int n, double omega);

} // namespace capflow::analysis
