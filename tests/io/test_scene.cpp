// Scenes are strict: unknown keys, wrong types and out-of-range values are refused with
// a message that names the key and the allowed range.
#include "capflow/core/error.hpp"
#include "capflow/io/scene.hpp"

#include <gtest/gtest.h>

#include <string>

namespace capflow::io {
namespace {

/// The InputError of parsing text, or a failure if it parses.
std::string error_of(const std::string& text)
{
    try {
        parse_scene(text, "test.toml");
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return {};
}

TEST(Scene, TheDefaultStorageIsTheOneMeasuredFasterForTheTube)
{
    // docs/performance.md: sparse, except fp32 populations across 160 cells and more.
    const auto storage = [](const std::string& numerics, int cells_per_a0) {
        return parse_scene("[channel]\nradius_over_a0 = 1.0\nlength_over_a0 = 2.0\n"
                           "cells_per_a0 = " +
                               std::to_string(cells_per_a0) + "\n[numerics]\n" + numerics,
                           "storage.toml")
            .numerics.storage;
    };
    const std::string fp32 = "precision = \"fp32\"\n";
    EXPECT_EQ(storage(fp32, 60), lbm::PopulationStorage::sparse);
    EXPECT_EQ(storage(fp32, 80), lbm::PopulationStorage::box);
    EXPECT_EQ(storage("precision = \"fp64\"\n", 160), lbm::PopulationStorage::sparse);
    EXPECT_EQ(storage(fp32 + "population_format = \"fp16s\"\n", 160),
              lbm::PopulationStorage::sparse);
    EXPECT_EQ(storage(fp32 + "storage = \"sparse\"\n", 80), lbm::PopulationStorage::sparse);
}

TEST(Scene, DefaultsAreThePapersTube)
{
    const Scene s = parse_scene("", "empty.toml");
    EXPECT_EQ(s.channel.shape, geometry::Shape::tube);
    EXPECT_DOUBLE_EQ(s.channel.radius_over_a0, 2.5);
    EXPECT_EQ(s.channel.cells_per_a0, 16);
    EXPECT_EQ(s.numerics.collision, lbm::CollisionKind::trt);
    EXPECT_DOUBLE_EQ(*s.flow.max_velocity, 0.05);
    EXPECT_EQ(s.numerics.storage, lbm::PopulationStorage::sparse);
}

TEST(Scene, ReadsEveryKey)
{
    const Scene s = parse_scene(R"(
[channel]
shape = "plates"
radius_over_a0 = 4.0
width_over_a0 = 8.0
length_over_a0 = 6.0
cells_per_a0 = 8
wall = "bounce-back"
[flow]
drive = "shear"
Re = 0.05
max_velocity = 0.02
initial = "rest"
[numerics]
collision = "mrt"
trt_magic = 0.25
precision = "fp32"
[run]
t_star_end = 5.0
sample_every = 0.5
profile_every = 1.0
progress_every = 3.0
)",
                                "full.toml");
    EXPECT_EQ(s.channel.shape, geometry::Shape::plates);
    EXPECT_DOUBLE_EQ(*s.channel.width_over_a0, 8.0);
    EXPECT_EQ(s.channel.wall, lbm::WallRuleKind::bounce_back);
    EXPECT_EQ(s.flow.drive, DriveKind::shear);
    EXPECT_EQ(s.flow.initial, InitialFlow::rest);
    EXPECT_EQ(s.numerics.collision, lbm::CollisionKind::mrt);
    EXPECT_EQ(s.numerics.precision, Precision::fp32);
    EXPECT_EQ(s.numerics.storage, lbm::PopulationStorage::box); // plates' default
    EXPECT_DOUBLE_EQ(s.run.progress_every, 3.0);
    const Scene box = parse_scene("[numerics]\nstorage = \"box\"\n", "box.toml");
    EXPECT_EQ(box.numerics.storage, lbm::PopulationStorage::box);
}

TEST(Scene, RefusesUnknownKeysAndSections)
{
    EXPECT_NE(error_of("[channel]\nradius = 2.0\n").find("channel.radius"), std::string::npos);
    EXPECT_NE(error_of("[fluid]\nRe = 1.0\n").find("unknown section"), std::string::npos);
    EXPECT_NE(error_of("[capsule]\nCa = 0.1\nradius = 1.0\n").find("capsule.radius"),
              std::string::npos);
    // The coupling keys exist only with a capsule: unused, hence refused, without one.
    EXPECT_NE(error_of("[numerics]\ndelta = \"roma3\"\n").find("numerics.delta"),
              std::string::npos);
}

TEST(Scene, ReadsTheCapsule)
{
    const Scene s = parse_scene("[capsule]\nlaw = \"neo-hookean\"\nCa = 0.2\n"
                                "initial_radial_position = 0.4\nmesh_level = 3\n"
                                "[numerics]\ndelta = \"roma3\"\nmembrane_integrator = \"euler\"\n",
                                "capsule.toml");
    ASSERT_TRUE(s.capsule.has_value());
    EXPECT_EQ(s.capsule->law, membrane::LawKind::neo_hookean);
    EXPECT_DOUBLE_EQ(s.capsule->capillary, 0.2);
    EXPECT_EQ(s.capsule->mesh_level, 3);
    EXPECT_EQ(s.numerics.delta, ibm::DeltaKind::roma3);
    EXPECT_EQ(s.numerics.membrane_integrator, MembraneIntegrator::euler);
    // skalak_C belongs to the Skalak law: unused (refused) for neo-Hookean.
    EXPECT_NE(
        error_of("[capsule]\nlaw = \"neo-hookean\"\nskalak_C = 10.0\n").find("capsule.skalak_C"),
        std::string::npos);
    EXPECT_NE(error_of("[capsule]\nviscosity_ratio = 5.0\n").find("capsule.viscosity_ratio"),
              std::string::npos);
    EXPECT_NE(error_of("[capsule]\nmesh_level = 7\n").find("[2, 6]"), std::string::npos);
}

TEST(Scene, RefusesWrongTypesAndRanges)
{
    EXPECT_NE(error_of("[channel]\ncells_per_a0 = 2.5\n").find("must be an integer"),
              std::string::npos);
    EXPECT_NE(error_of("[channel]\nshape = \"cone\"\n").find("tube | plates | duct"),
              std::string::npos);
    const std::string tau = error_of("[flow]\ntau = 0.5\n");
    EXPECT_NE(tau.find("flow.tau"), std::string::npos);
    EXPECT_NE(tau.find("[0.505, 10]"), std::string::npos);
    EXPECT_NE(error_of("[flow]\ntau = 0.8\nmax_velocity = 0.01\n").find("not both"),
              std::string::npos);
    EXPECT_NE(error_of("[flow]\nmax_velocity = 0.3\n").find("flow.max_velocity"),
              std::string::npos);
    EXPECT_NE(error_of("[channel]\nshape = \"plates\"\n").find("width_over_a0"), std::string::npos);
    EXPECT_NE(error_of("[flow]\ndrive = \"shear\"\n").find("plates"), std::string::npos);
    EXPECT_NE(error_of("[channel]\nlength_over_a0 = -1.0\n").find("(0, "), std::string::npos);
    const std::string storage = error_of("[numerics]\nstorage = \"dense\"\n");
    EXPECT_NE(storage.find("numerics.storage"), std::string::npos);
    EXPECT_NE(storage.find("box | sparse"), std::string::npos);
    // 16-bit populations hold fp32 arithmetic's only.
    const std::string format = error_of("[numerics]\npopulation_format = \"fp16s\"\n");
    EXPECT_NE(format.find("numerics.population_format"), std::string::npos);
    EXPECT_NE(format.find("numerics.precision = \"fp32\""), std::string::npos);
    EXPECT_NE(error_of("[numerics]\npopulation_format = \"fp8\"\n").find("full | fp16s"),
              std::string::npos);
    const Scene fp16s = parse_scene(
        "[numerics]\nprecision = \"fp32\"\npopulation_format = \"fp16s\"\n", "fp16s.toml");
    EXPECT_EQ(fp16s.numerics.population_format, lbm::PopulationFormat::fp16s);
    EXPECT_EQ(parse_scene("", "empty.toml").numerics.population_format,
              lbm::PopulationFormat::full);
}

TEST(Scene, ReportsTomlSyntaxErrors)
{
    EXPECT_NE(error_of("[channel\n").find("TOML syntax"), std::string::npos);
}

} // namespace
} // namespace capflow::io
