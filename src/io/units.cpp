#include "capflow/io/units.hpp"

#include "capflow/core/error.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace capflow::io {

namespace {

std::string str(double value)
{
    std::ostringstream out;
    out.precision(6);
    out << value;
    return out.str();
}

/// Area moduli (lattice units) beyond which the explicit coupling has failed in the
/// paper's cases (docs/validation.md). Fig. 2's coarse Ca = 0.05 (Ks = 20.2) blew up
/// within 16 steps with every collision operator. At tau > 5 less suffices: Fig. 2 at
/// Ca = 0.05 on the paper's lattice (Ks = 10.08, tau = 10) blew up within 1,500 steps on
/// the GPU with BGK, TRT and MRT, in fp32 and fp64, with either integrator or kernel;
/// at tau = 4-6 (Ks = 1.4-3.4, Gs falls as nu^2 at fixed Re) it ran, as Ca = 0.2
/// (Ks = 2.5) at tau = 10 ran to t* = 20.
constexpr double area_modulus_caution = 10.1;
constexpr double area_modulus_caution_at_high_tau = 5.0;
constexpr double high_tau = 5.0;
/// The same for the narrower kernels (docs/validation.md, twentieth session): the Fig. 5
/// case with the Roma 3-point kernel blew up within 32 steps at Ks = 8.04 (16 cells per
/// a0, Vmax = 0.05, tau = 1.7, H200, fp32), where the 4-point kernel runs to t* = 500;
/// with the 3-point kernel it ran to t* = 60 at Ks = 4.02 (8 cells per a0), 2.01 and 0.50
/// (16 cells at Vmax 0.025 and 0.0125; Ks falls as Vmax^2 at fixed Re and resolution).
/// The 2-point kernel, narrower still, ran only at Ks = 2.0 and takes the same bound.
constexpr double area_modulus_caution_narrow_kernel = 4.1;
/// Peak lattice velocity beyond which a capsule's migration carries an error of about
/// 10 % from the Mach number alone. In the time-step study at Re = 10 (docs/accuracy-cost.md,
/// the Fig. 5 case at 4, 8 and 16 cells per a0, tools/time_step_fit.py), the Mach term of
/// r_c/R at t* = 5 is 3.7 % in steady flow at Vmax = 0.05 and grows as Vmax^2, which
/// puts 9.5 % at 0.08; under A = 2 at Vmax = 0.05 (a drive of up to 2.2 times its mean
/// within t* <= 5) it is 7.6 %. It does not shrink with resolution. The equilibrium of the
/// pulsatile case is more sensitive (docs/validation.md, Fig. 5 at 4 cells per a0 with the
/// 3-point kernel): <r_c>/R = 0.099, 0.141, 0.153 at Vmax = 0.05, 0.025, 0.0125, a Vmax^2
/// error of 37 % and 10 % of its limit 0.157 at the first two, i.e. 10 % at a peak of 0.075;
/// at the paper's 16 cells per a0 (4-point kernel, GPU) 0.100, 0.134, 0.142: 31 % and 7 %
/// of the limit 0.145.
constexpr double capsule_peak_velocity_caution = 0.08;

void add_capsule_cautions(const Scene& scene, LatticeUnits& u, double support)
{
    const CapsuleScene& k = *scene.capsule;
    u.area_modulus = k.law == membrane::LawKind::skalak ? u.shear_modulus * (1.0 + 2.0 * k.skalak_c)
                                                        : 3.0 * u.shear_modulus;
    // Edge of the equilateral triangle with the icosphere's area per triangle,
    // 4 pi a0^2 / (20 4^level).
    u.mesh_spacing = u.a0 * std::sqrt(4.0 * std::numbers::pi / (5.0 * std::sqrt(3.0))) /
                     std::pow(2.0, k.mesh_level);
    if (u.mesh_spacing > support)
        u.cautions.push_back("capsule.mesh_level: membrane edges of about " + str(u.mesh_spacing) +
                             " cells exceed the " + to_string(scene.numerics.delta) +
                             " kernel's half-width (" + str(support) +
                             "): fluid can pass between nodes; raise mesh_level");
    else if (u.mesh_spacing < 1.0)
        u.cautions.push_back("capsule.mesh_level: membrane edges of about " + str(u.mesh_spacing) +
                             " cells, shorter than a lattice cell: node modes finer than the "
                             "kernel are not damped by the fluid; a capsule at rest on the axis "
                             "has been seen to wrinkle slowly (docs/validation.md)");
    if (u.peak_velocity > capsule_peak_velocity_caution) {
        // At fixed Re and resolution Vmax grows with tau, so a scene that sets tau lowers it.
        const std::string key = scene.flow.tau ? "flow.tau" : "flow.max_velocity";
        u.cautions.push_back(
            key + ": peak lattice velocity " + str(u.peak_velocity) + " (Mach " + str(u.mach) +
            "); at Re = 10 the Mach number's error in the capsule's r_c/R grew as Vmax^2: "
            "3.7 % in steady flow at Vmax 0.05, 7.6 % under A = 2 within t* <= 5, at every "
            "resolution (docs/accuracy-cost.md), and under A = 2 the equilibrium <r_c>/R "
            "was 31 % low at Vmax 0.05, 7 % at 0.025 (16 cells per a0, docs/validation.md); "
            "lower " +
            key + " for a sweep (the steps grow as 1/Vmax)");
    }
    if (u.area_modulus > area_modulus_caution)
        u.cautions.push_back("capsule.Ca: area modulus Ks = " + str(u.area_modulus) +
                             " in lattice units, above the " + str(area_modulus_caution) +
                             " this code has integrated stably (explicit coupling); raise Ca or "
                             "channel.cells_per_a0 (Gs falls as 1/resolution at fixed tau)");
    else if (u.area_modulus > area_modulus_caution_at_high_tau && u.tau > high_tau)
        u.cautions.push_back("flow.tau: at tau = " + str(u.tau) +
                             " the area modulus Ks = " + str(u.area_modulus) +
                             " (lattice units) exceeds " + str(area_modulus_caution_at_high_tau) +
                             "; the paper's Fig. 2 at Ca = 0.05 blew up so with every "
                             "collision operator; lower flow.tau (at fixed Re, Ks falls as "
                             "nu^2: tau = 5 gives Ks = 2.3 there)");
    else if (u.area_modulus > area_modulus_caution_narrow_kernel &&
             scene.numerics.delta != ibm::DeltaKind::peskin4)
        u.cautions.push_back("numerics.delta: the " + to_string(scene.numerics.delta) +
                             " kernel with the area modulus Ks = " + str(u.area_modulus) +
                             " (lattice units), above the " +
                             str(area_modulus_caution_narrow_kernel) +
                             " it has integrated stably: the paper's Fig. 5 at Ks = 8.04 blew "
                             "up within 32 steps with roma3, where peskin4 runs; use peskin4 "
                             "or lower flow.max_velocity (Ks falls as Vmax^2 at fixed Re)");
}

} // namespace

LatticeUnits derive_units(const Scene& scene)
{
    const ChannelScene& c = scene.channel;
    const FlowScene& f = scene.flow;
    LatticeUnits u;
    u.a0 = c.cells_per_a0;
    u.half_width = c.radius_over_a0 * c.cells_per_a0;
    if (u.half_width < 2.0)
        throw InputError("channel.cells_per_a0",
                         "gives a half-width of " + str(u.half_width) +
                             " cells; at least 2 cells are needed (raise cells_per_a0 or "
                             "radius_over_a0)");
    if (std::lround(c.length_over_a0 * c.cells_per_a0) < 1)
        throw InputError("channel.length_over_a0", "gives less than one cell along z");

    const geometry::Channel channel = geometry::make_channel(
        c.shape, u.half_width, c.width_over_a0.value_or(2.0 * c.radius_over_a0) * c.cells_per_a0,
        1);
    if (f.drive == DriveKind::pressure) {
        const double diameter = 2.0 * u.half_width;
        if (f.tau) {
            u.viscosity = (*f.tau - 0.5) / 3.0;
            u.max_velocity = f.reynolds * u.viscosity / diameter;
        } else {
            u.max_velocity = *f.max_velocity;
            u.viscosity = u.max_velocity * diameter / f.reynolds;
        }
        u.shear_rate = u.max_velocity / (4.0 * u.half_width);
        u.body_force0 =
            u.max_velocity * u.viscosity /
            (geometry::centre_velocity_coefficient(channel) * u.half_width * u.half_width);
        u.amplitude = f.pulsation_amplitude;
        u.omega = 2.0 * std::numbers::pi * f.pulsation_frequency * u.shear_rate;
        u.peak_velocity = (1.0 + std::abs(u.amplitude)) * u.max_velocity;
    } else {
        if (f.tau) {
            u.viscosity = (*f.tau - 0.5) / 3.0;
            u.max_velocity = f.reynolds * u.viscosity * u.half_width / (u.a0 * u.a0);
        } else {
            u.max_velocity = *f.max_velocity;
            u.viscosity = u.max_velocity / u.half_width * u.a0 * u.a0 / f.reynolds;
        }
        u.shear_rate = u.max_velocity / u.half_width;
        u.peak_velocity = u.max_velocity;
    }
    u.tau = 3.0 * u.viscosity + 0.5;
    u.steps_per_t_star = 1.0 / u.shear_rate;
    u.womersley = u.omega > 0.0 ? u.half_width * std::sqrt(u.omega / u.viscosity) : 0.0;
    u.mach = u.peak_velocity * std::sqrt(3.0);

    const std::string how = f.tau ? "flow.tau" : "flow.max_velocity";
    if (u.tau < tau_min || u.tau > tau_max)
        throw InputError(how, "gives tau = " + str(u.tau) + " (from Re = " + str(f.reynolds) +
                                  ", " + str(2.0 * u.half_width) +
                                  " cells across); allowed range [" + str(tau_min) + ", " +
                                  str(tau_max) + "]: change max_velocity, tau or the resolution");
    if (u.peak_velocity > peak_velocity_max)
        throw InputError(how,
                         "gives a peak lattice velocity (1 + |A|) Vmax = " + str(u.peak_velocity) +
                             " (Mach " + str(u.mach) + "); allowed at most " +
                             str(peak_velocity_max) + " (Mach 0.35): lower max_velocity or tau");
    if (u.pulsatile()) {
        const double steps_per_period = 2.0 * std::numbers::pi / u.omega;
        if (steps_per_period < steps_per_period_min)
            throw InputError("flow.pulsation_frequency",
                             "gives " + str(steps_per_period) + " steps per period; at least " +
                                 str(steps_per_period_min) +
                                 " are needed: lower f* or max_velocity, or raise the "
                                 "resolution");
    }
    if (scene.capsule) {
        const CapsuleScene& k = *scene.capsule;
        u.shear_modulus = u.viscosity * u.shear_rate * u.a0 / k.capillary;
        u.bending_modulus = k.bending_modulus * u.shear_modulus * u.a0 * u.a0;
        u.volume_stiffness = k.volume_stiffness * u.shear_modulus / u.a0;
        const double support = ibm::delta_half_width(scene.numerics.delta);
        if (u.a0 < 2.0 * support)
            throw InputError("channel.cells_per_a0",
                             "gives a capsule radius of " + str(u.a0) + " cells; the " +
                                 to_string(scene.numerics.delta) + " kernel needs at least " +
                                 str(2.0 * support) +
                                 " (its support must not span the capsule, or the membrane's "
                                 "opposite sides spread into the same cells)");
        if (c.shape != geometry::Shape::plates && u.a0 + 0.5 > u.half_width)
            throw InputError("channel.radius_over_a0",
                             "is " + str(c.radius_over_a0) +
                                 ": the capsule does not fit in the channel; allowed "
                                 "radius_over_a0 >= " +
                                 str(1.0 + 0.5 / u.a0) + " at " + str(u.a0) + " cells per a0");
        add_capsule_cautions(scene, u, support);
        // The membrane must start inside the fluid with at least half a cell to the wall
        // (the kernel's support may reach solid cells: they hold the wall's zero velocity
        // and take no force).
        const double outer = k.initial_radial_position * u.half_width + u.a0;
        if (c.shape != geometry::Shape::plates && outer + 0.5 > u.half_width)
            throw InputError(
                "capsule.initial_radial_position",
                "puts the membrane (a0 = " + str(u.a0) + " cells) " + str(outer) +
                    " cells from the axis, within half a cell of the wall at " + str(u.half_width) +
                    ": allowed r_c0/R <= " + str((u.half_width - u.a0 - 0.5) / u.half_width) +
                    " at this resolution");
        if (c.shape == geometry::Shape::plates && u.a0 + support >= u.half_width)
            throw InputError("channel.radius_over_a0",
                             "leaves no room for the capsule between the plates: H must exceed "
                             "a0 plus the kernel support (" +
                                 str(u.a0 + support) + " cells)");
        if (2.0 * (u.a0 + support) > c.length_over_a0 * c.cells_per_a0)
            throw InputError("channel.length_over_a0",
                             "is shorter than the capsule and its kernel support (" +
                                 str(2.0 * (u.a0 + support)) + " cells)");
    }
    u.n_steps = std::lround(scene.run.t_star_end * u.steps_per_t_star);
    u.sample_interval = std::max(1L, std::lround(scene.run.sample_every * u.steps_per_t_star));
    u.profile_interval = std::max(1L, std::lround(scene.run.profile_every * u.steps_per_t_star));
    return u;
}

geometry::Channel make_channel(const Scene& scene, const LatticeUnits& units)
{
    const ChannelScene& c = scene.channel;
    const double width = c.width_over_a0.value_or(2.0 * c.radius_over_a0) * c.cells_per_a0;
    const int nz = static_cast<int>(std::lround(c.length_over_a0 * c.cells_per_a0));
    geometry::Channel channel = geometry::make_channel(c.shape, units.half_width, width, nz);
    if (scene.flow.drive == DriveKind::shear) {
        channel.upper_wall_velocity = units.max_velocity;
        channel.lower_wall_velocity = -units.max_velocity;
    }
    return channel;
}

} // namespace capflow::io
