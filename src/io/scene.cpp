#include "capflow/io/scene.hpp"

#include "capflow/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

namespace capflow::io {

namespace {

std::string format_number(double value)
{
    std::ostringstream out;
    out << value;
    return out.str();
}

/// Reads the keys of one section and remembers which were used, so that
/// finish() can reject the rest.
class SectionReader {
public:
    SectionReader(const toml::table* table, std::string section)
        : m_table(table), m_section(std::move(section))
    {
    }

    std::string key(const std::string& name) const { return m_section + "." + name; }

    std::optional<double> number(const std::string& name)
    {
        const toml::node* node = find(name);
        if (node == nullptr)
            return std::nullopt;
        if (const auto v = node->value<double>();
            v && (node->is_floating_point() || node->is_integer()))
            return *v;
        throw InputError(key(name), "must be a number");
    }

    double number(const std::string& name, double fallback, double low, double high,
                  bool low_open = false)
    {
        const double value = number(name).value_or(fallback);
        check_range(name, value, low, high, low_open);
        return value;
    }

    std::optional<std::string> text(const std::string& name)
    {
        const toml::node* node = find(name);
        if (node == nullptr)
            return std::nullopt;
        if (const auto v = node->value<std::string>(); v && node->is_string())
            return *v;
        throw InputError(key(name), "must be a string");
    }

    std::string choice(const std::string& name, const std::string& fallback,
                       const std::vector<std::string>& allowed)
    {
        const std::string value = text(name).value_or(fallback);
        if (std::find(allowed.begin(), allowed.end(), value) == allowed.end()) {
            std::string list;
            for (const auto& option : allowed)
                list += (list.empty() ? "" : " | ") + option;
            throw InputError(key(name), "'" + value + "' is not one of " + list);
        }
        return value;
    }

    bool boolean(const std::string& name, bool fallback)
    {
        const toml::node* node = find(name);
        if (node == nullptr)
            return fallback;
        if (!node->is_boolean())
            throw InputError(key(name), "must be true or false");
        return *node->value<bool>();
    }

    int integer(const std::string& name, int fallback, int low, int high)
    {
        const toml::node* node = find(name);
        int value = fallback;
        if (node != nullptr) {
            if (!node->is_integer())
                throw InputError(key(name), "must be an integer");
            value = static_cast<int>(*node->value<std::int64_t>());
        }
        if (value < low || value > high)
            throw InputError(key(name), "is " + std::to_string(value) + "; allowed range [" +
                                            std::to_string(low) + ", " + std::to_string(high) +
                                            "]");
        return value;
    }

    void check_range(const std::string& name, double value, double low, double high,
                     bool low_open = false) const
    {
        const bool below = low_open ? !(value > low) : !(value >= low);
        if (below || !(value <= high) || !std::isfinite(value))
            throw InputError(key(name), "is " + format_number(value) + "; allowed range " +
                                            (low_open ? "(" : "[") + format_number(low) + ", " +
                                            format_number(high) + "]");
    }

    /// Every key of the section must have been read.
    void finish() const
    {
        if (m_table == nullptr)
            return;
        for (const auto& [name, node] : *m_table)
            if (m_used.count(std::string(name.str())) == 0)
                throw InputError(key(std::string(name.str())),
                                 "unknown key (see docs/scenes.md for the keys of [" + m_section +
                                     "])");
    }

private:
    const toml::node* find(const std::string& name)
    {
        m_used.insert(name);
        return m_table == nullptr ? nullptr : m_table->get(name);
    }

    const toml::table* m_table;
    std::string m_section;
    std::set<std::string> m_used;
};

const toml::table* section(const toml::table& root, const std::string& name)
{
    const toml::node* node = root.get(name);
    if (node == nullptr)
        return nullptr;
    if (!node->is_table())
        throw InputError(name, "must be a table [" + name + "]");
    return node->as_table();
}

ChannelScene read_channel(SectionReader& r)
{
    ChannelScene c;
    c.shape = geometry::parse_shape(r.choice("shape", "tube", {"tube", "plates", "duct"}));
    c.radius_over_a0 = r.number("radius_over_a0", c.radius_over_a0, 0.25, 1000.0);
    c.length_over_a0 = r.number("length_over_a0", c.length_over_a0, 0.0, 1e5, true);
    c.width_over_a0 = r.number("width_over_a0");
    if (c.width_over_a0) {
        if (c.shape == geometry::Shape::tube)
            throw InputError(r.key("width_over_a0"), "applies to plates and duct, not to a tube");
        r.check_range("width_over_a0", *c.width_over_a0, 0.0, 1e5, true);
    } else if (c.shape == geometry::Shape::plates) {
        throw InputError(r.key("width_over_a0"),
                         "is required for plates (the periodic extent along x, in a0)");
    }
    c.cells_per_a0 = r.integer("cells_per_a0", c.cells_per_a0, 1, 512);
    c.wall = r.choice("wall", "bouzidi", {"bounce-back", "bouzidi"}) == "bouzidi"
                 ? lbm::WallRuleKind::bouzidi
                 : lbm::WallRuleKind::bounce_back;
    return c;
}

FlowScene read_flow(SectionReader& r, const ChannelScene& channel)
{
    FlowScene f;
    f.drive = r.choice("drive", "pressure", {"pressure", "shear"}) == "shear" ? DriveKind::shear
                                                                              : DriveKind::pressure;
    if (f.drive == DriveKind::shear && channel.shape != geometry::Shape::plates)
        throw InputError(r.key("drive"), "'shear' needs channel.shape = \"plates\"");
    f.reynolds = r.number("Re", f.reynolds, 0.0, 5000.0, true);
    f.pulsation_frequency = r.number("pulsation_frequency", 0.0, 0.0, 100.0);
    f.pulsation_amplitude = r.number("pulsation_amplitude", 0.0, -10.0, 10.0);
    if (f.drive == DriveKind::shear &&
        (f.pulsation_frequency != 0.0 || f.pulsation_amplitude != 0.0))
        throw InputError(r.key("pulsation_amplitude"),
                         "a shear drive is steady: pulsation_frequency and pulsation_amplitude "
                         "must be 0");
    f.max_velocity = r.number("max_velocity");
    f.tau = r.number("tau");
    if (f.max_velocity && f.tau)
        throw InputError(r.key("tau"), "give either flow.max_velocity or flow.tau, not both");
    if (f.max_velocity)
        r.check_range("max_velocity", *f.max_velocity, 0.0, 0.2, true);
    if (f.tau)
        r.check_range("tau", *f.tau, 0.505, 10.0);
    if (!f.max_velocity && !f.tau)
        f.max_velocity = 0.05;
    f.initial = r.choice("initial", "developed", {"developed", "rest"}) == "rest"
                    ? InitialFlow::rest
                    : InitialFlow::developed;
    const bool pulsatile = f.pulsation_amplitude != 0.0 && f.pulsation_frequency > 0.0;
    if (f.initial == InitialFlow::developed && channel.shape == geometry::Shape::duct && pulsatile)
        throw InputError(r.key("initial"),
                         "'developed' needs an exact solution, which a pulsatile duct lacks: "
                         "use \"rest\"");
    return f;
}

NumericsScene read_numerics(SectionReader& r, const ChannelScene& channel, bool with_capsule)
{
    NumericsScene n;
    const std::string collision = r.choice("collision", "trt", {"bgk", "trt", "mrt"});
    n.collision = collision == "bgk"   ? lbm::CollisionKind::bgk
                  : collision == "trt" ? lbm::CollisionKind::trt
                                       : lbm::CollisionKind::mrt;
    n.trt_magic = r.number("trt_magic", n.trt_magic, 0.0, 1.0, true);
    n.precision = r.choice("precision", "fp64", {"fp32", "fp64"}) == "fp32" ? Precision::fp32
                                                                            : Precision::fp64;
    // Stored in 16 bits, the populations of fp32 arithmetic (lbm/kernels/population_format.hpp);
    // fp64 arithmetic stored in fp16 would spend its precision for nothing.
    n.population_format = r.choice("population_format", "full", {"full", "fp16s"}) == "fp16s"
                              ? lbm::PopulationFormat::fp16s
                              : lbm::PopulationFormat::full;
    if (n.population_format == lbm::PopulationFormat::fp16s && n.precision != Precision::fp32)
        throw InputError(r.key("population_format"),
                         "is \"fp16s\", which stores fp32 arithmetic's populations in 16 bits: "
                         "it needs numerics.precision = \"fp32\" (allowed with fp64: \"full\")");
    // Where each storage was measured faster (docs/performance.md, twentieth and
    // twenty-seventh sessions): the sparse storage for a tube, whose box is 21 % solid on the
    // paper's lattice, except fp32 populations across 160 cells and more, where the box's
    // aligned rows win (H100: sparse +28 % at D = 120, box +9 % at 160 and +20 % at 320; fp64
    // and fp16s: sparse at every D). Plates have no solid cells and the duct's were not timed.
    const bool fp32_populations =
        n.precision == Precision::fp32 && n.population_format == lbm::PopulationFormat::full;
    const bool wide = 2.0 * channel.radius_over_a0 * channel.cells_per_a0 >= 160.0;
    const char* storage =
        channel.shape == geometry::Shape::tube && !(fp32_populations && wide) ? "sparse" : "box";
    n.storage = r.choice("storage", storage, {"box", "sparse"}) == "sparse"
                    ? lbm::PopulationStorage::sparse
                    : lbm::PopulationStorage::box;
    // The coupling keys are unused, hence refused, without a capsule.
    if (with_capsule) {
        const std::string delta = r.choice("delta", "peskin4", {"peskin4", "roma3", "linear2"});
        n.delta = delta == "peskin4" ? ibm::DeltaKind::peskin4
                  : delta == "roma3" ? ibm::DeltaKind::roma3
                                     : ibm::DeltaKind::linear2;
        n.membrane_integrator = r.choice("membrane_integrator", "rk4", {"euler", "rk4"}) == "euler"
                                    ? MembraneIntegrator::euler
                                    : MembraneIntegrator::rk4;
    }
    return n;
}

CapsuleScene read_capsule(SectionReader& r)
{
    CapsuleScene c;
    c.shape = r.choice("shape", "sphere", {"sphere", "biconcave"}) == "biconcave"
                  ? CapsuleShape::biconcave
                  : CapsuleShape::sphere;
    c.law = r.choice("law", "skalak", {"skalak", "neo-hookean"}) == "neo-hookean"
                ? membrane::LawKind::neo_hookean
                : membrane::LawKind::skalak;
    c.capillary = r.number("Ca", c.capillary, 0.0, 100.0, true);
    if (c.law == membrane::LawKind::skalak)
        c.skalak_c = r.number("skalak_C", c.skalak_c, 0.0, 1e4);
    c.bending_modulus = r.number("bending_modulus", c.bending_modulus, 0.0, 10.0);
    c.volume_stiffness = r.number("volume_stiffness", c.volume_stiffness, 0.0, 1e5);
    c.volume_projection = r.boolean("volume_projection", c.volume_projection);
    c.viscosity_ratio = r.number("viscosity_ratio", c.viscosity_ratio, 0.0, 1e3, true);
    if (c.viscosity_ratio != 1.0)
        throw InputError(r.key("viscosity_ratio"),
                         "is " + format_number(c.viscosity_ratio) +
                             "; this version supports only 1 (the inner-fluid indicator and "
                             "viscosity field are not implemented yet)");
    c.initial_radial_position =
        r.number("initial_radial_position", c.initial_radial_position, 0.0, 1.0);
    c.initial_axial_position =
        r.number("initial_axial_position", c.initial_axial_position, 0.0, 1.0);
    c.mesh_level = r.integer("mesh_level", c.mesh_level, 2, 6);
    return c;
}

RunScene read_run(SectionReader& r)
{
    RunScene run;
    run.t_star_end = r.number("t_star_end", run.t_star_end, 0.0, 1e7, true);
    run.sample_every = r.number("sample_every", run.t_star_end / 100.0, 0.0, run.t_star_end, true);
    run.profile_every = r.number("profile_every", run.t_star_end / 10.0, 0.0, run.t_star_end, true);
    run.progress_every = r.number("progress_every", run.progress_every, 0.0, 1e6, true);
    run.checkpoint_every = r.number("checkpoint_every", 0.0, 0.0, 1e7);
    run.checkpoint_keep = r.integer("checkpoint_keep", run.checkpoint_keep, 1, 1000);
    run.snapshot_every = r.number("snapshot_every", 0.0, 0.0, 1e7);
    run.snapshot_stride = r.integer("snapshot_stride", run.snapshot_stride, 1, 64);
    run.snapshot_midplanes = r.boolean("snapshot_midplanes", run.snapshot_midplanes);
    return run;
}

} // namespace

Scene parse_scene(const std::string& text, const std::string& name)
{
    toml::table root;
    try {
        root = toml::parse(text, name);
    } catch (const toml::parse_error& e) {
        std::ostringstream where;
        where << e.source().begin;
        throw InputError(name, std::string("TOML syntax: ") + std::string(e.description()) +
                                   " at " + where.str());
    }
    for (const auto& [key, node] : root) {
        const std::string k(key.str());
        if (k != "channel" && k != "flow" && k != "numerics" && k != "run" && k != "capsule")
            throw InputError(k, "unknown section (allowed: [channel] [flow] [capsule] "
                                "[numerics] [run])");
    }
    Scene scene;
    scene.name = name;
    scene.text = text;
    SectionReader channel(section(root, "channel"), "channel");
    scene.channel = read_channel(channel);
    channel.finish();
    SectionReader flow(section(root, "flow"), "flow");
    scene.flow = read_flow(flow, scene.channel);
    flow.finish();
    if (const toml::table* capsule_table = section(root, "capsule")) {
        SectionReader capsule(capsule_table, "capsule");
        scene.capsule = read_capsule(capsule);
        capsule.finish();
    }
    SectionReader numerics(section(root, "numerics"), "numerics");
    scene.numerics = read_numerics(numerics, scene.channel, scene.capsule.has_value());
    numerics.finish();
    SectionReader run(section(root, "run"), "run");
    scene.run = read_run(run);
    run.finish();
    return scene;
}

Scene read_scene(const std::string& path)
{
    std::ifstream file(path);
    if (!file)
        throw InputError(path, "cannot open the scene file");
    std::stringstream buffer;
    buffer << file.rdbuf();
    return parse_scene(buffer.str(), path);
}

std::string to_string(lbm::CollisionKind kind)
{
    switch (kind) {
    case lbm::CollisionKind::bgk:
        return "bgk";
    case lbm::CollisionKind::trt:
        return "trt";
    default:
        return "mrt";
    }
}

std::string to_string(lbm::WallRuleKind kind)
{
    return kind == lbm::WallRuleKind::bouzidi ? "bouzidi" : "bounce-back";
}

std::string to_string(membrane::LawKind law)
{
    return law == membrane::LawKind::skalak ? "skalak" : "neo-hookean";
}

std::string to_string(lbm::PopulationFormat format)
{
    return format == lbm::PopulationFormat::fp16s ? "fp16s" : "full";
}

std::string to_string(lbm::PopulationStorage storage)
{
    return storage == lbm::PopulationStorage::sparse ? "sparse" : "box";
}

std::string to_string(ibm::DeltaKind delta)
{
    return delta == ibm::DeltaKind::peskin4 ? "peskin4"
           : delta == ibm::DeltaKind::roma3 ? "roma3"
                                            : "linear2";
}

std::string to_string(MembraneIntegrator integrator)
{
    return integrator == MembraneIntegrator::rk4 ? "rk4" : "euler";
}

std::string to_string(CapsuleShape shape)
{
    return shape == CapsuleShape::sphere ? "sphere" : "biconcave";
}

std::string to_string(Precision precision)
{
    return precision == Precision::fp32 ? "fp32" : "fp64";
}

} // namespace capflow::io
