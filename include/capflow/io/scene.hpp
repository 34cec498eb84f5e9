#pragma once
/// The scene: a TOML file read once into a validated, immutable description.
///
/// Reading is strict: an unknown section or key, a wrong type or a value out of
/// range is an InputError naming the key and the allowed range (docs/scenes.md
/// documents every key). Physical numbers stay non-dimensional here; the units
/// module turns them into lattice units.

#include "capflow/geometry/channel.hpp"
#include "capflow/ibm/delta.hpp"
#include "capflow/lbm/kernels/collision.hpp"
#include "capflow/lbm/kernels/stream.hpp"
#include "capflow/membrane/constitutive.hpp"

#include <optional>
#include <string>

namespace capflow::io {

enum class Precision { fp32, fp64 };
enum class DriveKind { pressure, shear };
enum class InitialFlow { developed, rest };

struct ChannelScene {
    geometry::Shape shape = geometry::Shape::tube;
    double radius_over_a0 = 2.5;         ///< R/a0 (plates, duct: half-width H/a0)
    double length_over_a0 = 20.0;        ///< periodic length L/a0
    std::optional<double> width_over_a0; ///< plates: periodic x extent; duct: full x width
    int cells_per_a0 = 16;               ///< lattice cells per capsule radius a0
    lbm::WallRuleKind wall = lbm::WallRuleKind::bouzidi;
};

struct FlowScene {
    DriveKind drive = DriveKind::pressure;
    double reynolds = 10.0;             ///< pressure: rho D Vmax/mu0; shear: rho gdot a0^2/mu0
    double pulsation_frequency = 0.0;   ///< f* = f / gamma_m
    double pulsation_amplitude = 0.0;   ///< A = dp_a/dp_0
    std::optional<double> max_velocity; ///< Vmax (pressure) or U (shear), lattice units
    std::optional<double> tau;          ///< relaxation time instead of max_velocity
    InitialFlow initial = InitialFlow::developed;
};

enum class CapsuleShape { sphere, biconcave };
enum class MembraneIntegrator { euler, rk4 };

struct CapsuleScene {
    CapsuleShape shape = CapsuleShape::sphere;
    membrane::LawKind law = membrane::LawKind::skalak;
    double capillary = 0.05;              ///< Ca = mu0 gamma a0 / Gs
    double skalak_c = 100.0;              ///< C of the Skalak law
    double bending_modulus = 0.0;         ///< k_b / (Gs a0^2); 0: no bending stage
    double volume_stiffness = 0.0;        ///< k_v / (Gs / a0) of the volume penalty; 0: none
    bool volume_projection = true;        ///< restore the volume each step (projection)
    double viscosity_ratio = 1.0;         ///< lambda (only 1 in this version)
    double initial_radial_position = 0.0; ///< r_c0 / R, displaced along +x
    double initial_axial_position = 0.5;  ///< z_c0 / L
    int mesh_level = 4;                   ///< icosphere subdivisions (4: 5120 triangles)
};

struct NumericsScene {
    lbm::CollisionKind collision = lbm::CollisionKind::trt;
    double trt_magic = 3.0 / 16.0;
    Precision precision = Precision::fp64;
    lbm::PopulationStorage storage = lbm::PopulationStorage::box; ///< read: sparse for a tube
    lbm::PopulationFormat population_format = lbm::PopulationFormat::full; ///< fp16s: fp32 only
    ibm::DeltaKind delta = ibm::DeltaKind::peskin4;                        ///< with a capsule only
    MembraneIntegrator membrane_integrator = MembraneIntegrator::rk4;      ///< with a capsule only
};

struct RunScene {
    double t_star_end = 10.0;
    double sample_every = 0.1;       ///< in t*
    double profile_every = 1.0;      ///< in t*
    double progress_every = 10.0;    ///< wall-clock seconds between progress lines
    double checkpoint_every = 0.0;   ///< in t*; 0: only on a signal
    int checkpoint_keep = 3;         ///< newest checkpoints kept
    double snapshot_every = 0.0;     ///< in t*; 0: no snapshots
    int snapshot_stride = 1;         ///< lattice cells between snapshot points (decimation)
    bool snapshot_midplanes = false; ///< also the two full-resolution planes through the axis
};

struct Scene {
    std::string name; ///< file name, for messages
    std::string text; ///< the full TOML text (summaries, later checkpoints)
    ChannelScene channel;
    FlowScene flow;
    NumericsScene numerics;
    RunScene run;
    std::optional<CapsuleScene> capsule; ///< absent: no membrane, no coupling stages
};

/// Parses and validates scene text; name is used in messages.
Scene parse_scene(const std::string& text, const std::string& name);
/// Reads and validates a scene file.
Scene read_scene(const std::string& path);

std::string to_string(lbm::CollisionKind kind);
std::string to_string(lbm::WallRuleKind kind);
std::string to_string(Precision precision);
std::string to_string(lbm::PopulationStorage storage);
std::string to_string(lbm::PopulationFormat format);
std::string to_string(membrane::LawKind law);
std::string to_string(ibm::DeltaKind delta);
std::string to_string(MembraneIntegrator integrator);
std::string to_string(CapsuleShape shape);

} // namespace capflow::io
