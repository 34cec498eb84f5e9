#pragma once
/// Conversion of the scene's non-dimensional numbers into lattice units, done once.
///
/// Pressure drive (the paper's definitions): Re = D Vmax / nu with D = 2R,
/// gamma_m = Vm/D = Vmax/(4R), t* = gamma_m t, f* = f/gamma_m, and the force density
/// F0 = -dp0/dz = Vmax nu / (c H^2) with c the channel's centre-velocity coefficient
/// (1/4 tube, 1/2 plates, series value for a duct).
/// Shear drive (plates moving at +-U): gamma = U/H, Re = gamma a0^2 / nu, t* = gamma t.
/// Limits (refused with the key and the range): 0.505 <= tau <= 10; peak lattice
/// velocity (1 + |A|) Vmax <= 0.2, i.e. Mach <= 0.35; at least 50 steps per period.
/// A capsule must lie inside the channel with the delta kernel's support clear of the
/// wall: r_c0 R + a0 + (half-width of the kernel) < R, and fit the periodic length.

#include "capflow/geometry/channel.hpp"
#include "capflow/io/scene.hpp"

#include <string>
#include <vector>

namespace capflow::io {

inline constexpr double tau_min = 0.505;
inline constexpr double tau_max = 10.0;
inline constexpr double peak_velocity_max = 0.2;
inline constexpr double steps_per_period_min = 50.0;

struct LatticeUnits {
    double a0 = 0.0;           ///< capsule radius in cells
    double half_width = 0.0;   ///< R or H in cells
    double viscosity = 0.0;    ///< nu
    double tau = 0.0;          ///< 3 nu + 1/2
    double max_velocity = 0.0; ///< Vmax (pressure) or U (shear)
    double shear_rate = 0.0;   ///< gamma_m (pressure) or gamma (shear), per step
    double steps_per_t_star = 0.0;
    double body_force0 = 0.0;   ///< F0, zero for shear
    double amplitude = 0.0;     ///< A
    double omega = 0.0;         ///< pulsation angular frequency, rad per step
    double womersley = 0.0;     ///< alpha = H sqrt(omega/nu)
    double peak_velocity = 0.0; ///< bound on the lattice velocity used for the Mach check
    double mach = 0.0;          ///< peak_velocity / c_s
    long n_steps = 0;           ///< steps to reach t_star_end
    long sample_interval = 1;   ///< steps between samples
    long profile_interval = 1;  ///< steps between profiles
    bool pulsatile() const { return amplitude != 0.0 && omega > 0.0; }

    // Capsule (zero without one). Ca = mu0 gamma a0 / Gs with gamma = gamma_m =
    // Vmax/(4R) (pressure drive, the paper) or U/H (shear); rho = 1, mu0 = nu.
    double shear_modulus = 0.0;    ///< Gs
    double bending_modulus = 0.0;  ///< k_b = (k_b/(Gs a0^2)) Gs a0^2
    double volume_stiffness = 0.0; ///< k_v = (k_v a0/Gs) Gs / a0
    double area_modulus = 0.0;     ///< Ks: Gs (1 + 2C) Skalak, 3 Gs neo-Hookean
    double mesh_spacing = 0.0;     ///< typical membrane edge in cells (equal-area estimate)

    /// Choices that run but may cost accuracy or stability (printed by check and run),
    /// each naming its scene key.
    std::vector<std::string> cautions;
};

/// Derives lattice units and checks stability and accuracy limits.
LatticeUnits derive_units(const Scene& scene);

/// The channel of the scene in lattice units (box size, wall velocities).
geometry::Channel make_channel(const Scene& scene, const LatticeUnits& units);

} // namespace capflow::io
