#pragma once
/// The scene: a TOML file read once into a validated, immutable description.
///
/// Reading is strict: an unknown section or key, a wrong type or a value out of
/// range is an InputError naming the key and the allowed range (docs/scenes.md
/// documents every key). Physical numbers stay non-dimensional here; the units
/// module turns them into lattice units.

#include "capflow/geometry/channel.hpp"
#include "capflow/lbm/kernels/collision.hpp"
#include "capflow/lbm/kernels/stream.hpp"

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

struct NumericsScene {
    lbm::CollisionKind collision = lbm::CollisionKind::trt;
    double trt_magic = 3.0 / 16.0;
    Precision precision = Precision::fp64;
};

struct RunScene {
    double t_star_end = 10.0;
    double sample_every = 0.1;    ///< in t*
    double profile_every = 1.0;   ///< in t*
    double progress_every = 10.0; ///< wall-clock seconds between progress lines
};

struct Scene {
    std::string name; ///< file name, for messages
    std::string text; ///< the full TOML text (summaries, later checkpoints)
    ChannelScene channel;
    FlowScene flow;
    NumericsScene numerics;
    RunScene run;
};

/// Parses and validates scene text; name is used in messages.
Scene parse_scene(const std::string& text, const std::string& name);
/// Reads and validates a scene file.
Scene read_scene(const std::string& path);

std::string to_string(lbm::CollisionKind kind);
std::string to_string(lbm::WallRuleKind kind);
std::string to_string(Precision precision);

} // namespace capflow::io
