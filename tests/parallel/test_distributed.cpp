// The channel split over ranks gives the run of one rank: the fluid bitwise, the capsule
// to the round-off of re-associated interpolation sums. Each rank also runs the whole
// channel alone (Communicator::self) as the reference.
#include "capflow/app/simulation.hpp"
#include "capflow/core/device_memory.hpp"
#include "capflow/geometry/wall_links.hpp"
#include "capflow/io/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace capflow::app {
namespace {

/// alpha = 3, Bouzidi walls (mass correction every 64 steps, summed per slice in global
/// order), 7 slices along z: uneven slabs on 2 and 3 ranks.
const char* const womersley_slices = R"(
[channel]
radius_over_a0 = 1.0
length_over_a0 = 0.4375
cells_per_a0 = 16
wall = "bouzidi"
[flow]
Re = 10.0
pulsation_frequency = 1.14592
pulsation_amplitude = 2.0
[run]
t_star_end = 1.0
)";

TEST(Distributed, WomersleyFieldsEqualTheSingleRankRunBitwise)
{
    const io::Scene scene = io::parse_scene(womersley_slices, "womersley.toml");
    FluidSimulation<double> distributed(scene);
    FluidSimulation<double> alone(scene, false, parallel::Communicator::self());
    for (int s = 0; s < 300; ++s) {
        distributed.advance();
        alone.advance();
    }
    const std::vector<double> mine = distributed.slab_populations();
    const std::vector<double> all = alone.slab_populations();
    const auto n_slice = static_cast<std::size_t>(alone.channel().nx) * alone.channel().ny;
    const auto nl = static_cast<std::size_t>(distributed.slabs().local_count());
    const auto begin = static_cast<std::size_t>(distributed.slabs().local_begin());
    const auto nz = static_cast<std::size_t>(alone.channel().nz);
    std::size_t differing = 0;
    for (std::size_t q = 0; q < 19; ++q)
        for (std::size_t c = 0; c < nl * n_slice; ++c)
            differing += mine[q * nl * n_slice + c] != all[q * nz * n_slice + begin * n_slice + c];
    EXPECT_EQ(differing, 0u) << "populations differing from the single-rank run";
    // The samples and the profile sum per slice in global slice order: bitwise the
    // single rank's too (so timeseries.csv and profiles.csv do not depend on the ranks).
    const FlowSample a = distributed.sample(), b = alone.sample();
    EXPECT_EQ(a.flow_rate, b.flow_rate);
    EXPECT_EQ(a.l2_error, b.l2_error);
    EXPECT_EQ(a.centreline_velocity, b.centreline_velocity);
    EXPECT_EQ(a.centreline_velocity_exact, b.centreline_velocity_exact);
    EXPECT_EQ(a.max_velocity, b.max_velocity);
    const FlowProfile pa = distributed.profile(), pb = alone.profile();
    EXPECT_EQ(pa.coordinate, pb.coordinate);
    EXPECT_EQ(pa.velocity, pb.velocity);
    EXPECT_EQ(pa.exact, pb.exact);
}

/// The capsule scene of the tests below: a Ca = 0.2 Skalak capsule (level 3) at Re = 10
/// in a tube of R = 10 cells and the given length, released at r0 = 0.3 R, z0 = a L.
io::Scene capsule_scene(double length_over_a0, double axial_position)
{
    return io::parse_scene(R"(
[channel]
radius_over_a0 = 2.5
length_over_a0 = )" + std::to_string(length_over_a0) +
                               R"(
cells_per_a0 = 4
[flow]
Re = 10.0
[capsule]
Ca = 0.2
bending_modulus = 7.8e-3
initial_radial_position = 0.3
initial_axial_position = )" + std::to_string(axial_position) +
                               R"(
mesh_level = 3
[run]
t_star_end = 1.0
)",
                           "capsule.toml");
}

/// Runs `steps` steps of the scene split over the world's ranks and alone on each rank
/// (Communicator::self), comparing every `every` steps. The nodes' velocities are sums
/// over the ranks' cells, re-associated against the single-rank sum: ~1e-16 relative per
/// step, not amplified over a few hundred steps of a stable capsule, so 1e-9 relative
/// bounds the observables with room. `after_step` sees the split run after each step.
/// Returns the single-rank capsule's last sample.
CapsuleSample
expect_single_rank_run(const io::Scene& scene, int steps, int every,
                       const std::function<void(Simulation<double>&, int)>& after_step)
{
    Simulation<double> distributed(scene);
    EXPECT_EQ(distributed.fluid().slabs().n_ranks, parallel::Communicator::world().size());
    io::Scene reference = scene;
    FluidSimulation<double> alone_fluid(reference, false, parallel::Communicator::self());
    CapsuleStage<double> alone_capsule(reference, alone_fluid);
    for (int s = 1; s <= steps; ++s) {
        distributed.advance();
        alone_capsule.advance(alone_fluid);
        alone_fluid.advance();
        after_step(distributed, s);
        if (s % every != 0)
            continue;
        const CapsuleSample a = distributed.capsule()->sample();
        const CapsuleSample b = alone_capsule.sample();
        EXPECT_NEAR(a.r_over_R, b.r_over_R, 1e-9 * b.r_over_R) << "step " << s;
        EXPECT_NEAR(a.z_over_D, b.z_over_D, 1e-9 * b.z_over_D) << "step " << s;
        EXPECT_NEAR(a.d12, b.d12, 1e-9 * b.d12) << "step " << s;
        EXPECT_NEAR(a.t_iso_mean, b.t_iso_mean, 1e-9 * std::abs(b.t_iso_mean)) << "step " << s;
        const FlowSample fa = distributed.fluid().sample(), fb = alone_fluid.sample();
        EXPECT_NEAR(fa.max_velocity, fb.max_velocity, 1e-9 * fb.max_velocity) << "step " << s;
        EXPECT_NEAR(fa.flow_rate, fb.flow_rate, 1e-9 * fb.flow_rate) << "step " << s;
    }
    return alone_capsule.sample();
}

TEST(Distributed, CapsuleCrossingRanksAndThePeriodicEndFollowsTheSingleRankRun)
{
    // Released near the periodic end (z0 = 0.85 L, L = 40 cells), the capsule travels
    // ~18 cells in 400 steps: through the end and, on 3 ranks, across a slab boundary, so
    // its owner changes.
    std::vector<int> owners;
    const CapsuleSample last = expect_single_rank_run(
        capsule_scene(10.0, 0.85), 400, 50, [&](Simulation<double>& distributed, int s) {
            if (s % 50 == 0)
                owners.push_back(distributed.capsule()->owner());
        });
    // The capsule went through the periodic end (z unwrapped beyond L = 40 cells).
    EXPECT_GT(last.z_over_D * 20.0, 40.0);
    if (parallel::Communicator::world().size() > 1) {
        EXPECT_NE(owners.front(), owners.back()) << "ownership never moved";
    }
}

TEST(Distributed, CouplingBesideTheSlabAndItsTravellingFacesFollowsTheSingleRankRun)
{
    // A capsule inside the first slab (L = 80 cells), its reach (slices ~4-19) away from
    // the slab's faces on 2 and 3 ranks: the faces are computed and sent first, the
    // coupling runs while they travel and the unforced slices run, the forced slices
    // follow it. The result must be that of coupling then fluid on one rank.
    int steps_with_free_faces = 0;
    expect_single_rank_run(capsule_scene(20.0, 0.15), 100, 25,
                           [&](Simulation<double>& distributed, int) {
                               const FluidSimulation<double>& fluid = distributed.fluid();
                               const int n_local = fluid.slabs().local_count();
                               if (!fluid.slice_forced(1) && !fluid.slice_forced(n_local))
                                   ++steps_with_free_faces;
                           });
    // The path under test was taken: on this rank neither face was forced in most steps.
    EXPECT_GT(steps_with_free_faces, 50);
}

TEST(Distributed, TheForceFieldIsReadOnlyInTheForcedSlicesAcrossThePeriodicEnd)
{
    // A force in the global slices nz-2 .. 2 (through the periodic end, and on 2 or 3
    // ranks across slab boundaries). Declaring exactly those slices forced must give the
    // populations of the run that reads the field everywhere, bitwise; declaring other
    // slices must lose the force (else the unforced kernel is not the one that runs).
    const io::Scene scene = io::parse_scene(R"(
[channel]
radius_over_a0 = 2.5
length_over_a0 = 4.0
cells_per_a0 = 4
[flow]
Re = 10.0
[capsule]
Ca = 0.2
mesh_level = 2
[run]
t_star_end = 1.0
)",
                                            "forced.toml");
    FluidSimulation<double> everywhere(scene), forced(scene), elsewhere(scene);
    const int nz = everywhere.channel().nz;
    const int begin = everywhere.slabs().local_begin(), nl = everywhere.slabs().local_count();
    const auto n_slice =
        static_cast<std::size_t>(everywhere.channel().nx) * everywhere.channel().ny;
    const std::size_t n_cells = n_slice * static_cast<std::size_t>(nl + 2);
    std::vector<double> field(3 * n_cells, 0.0);
    for (int k = 1; k <= nl; ++k) {
        const int g = begin + k - 1;
        if (g >= nz - 2 || g <= 2)
            for (std::size_t c = 0; c < n_slice; ++c) {
                field[k * n_slice + c] = 2e-5;               // x
                field[2 * n_cells + k * n_slice + c] = 1e-5; // z
            }
    }
    for (FluidSimulation<double>* sim : {&everywhere, &forced, &elsewhere})
        memory::copy_to_device(sim->force_field(), field.data(), field.size() * sizeof(double));
    forced.set_forced_slices(nz - 2, 5);
    elsewhere.set_forced_slices(4, nz - 7);
    for (int s = 0; s < 20; ++s)
        for (FluidSimulation<double>* sim : {&everywhere, &forced, &elsewhere})
            sim->advance();
    const std::vector<double> reference = everywhere.slab_populations();
    const std::vector<double> same = forced.slab_populations();
    const std::vector<double> other = elsewhere.slab_populations();
    std::size_t differing = 0, lost = 0;
    for (std::size_t i = 0; i < reference.size(); ++i) {
        differing += reference[i] != same[i];
        lost += reference[i] != other[i];
    }
    EXPECT_EQ(differing, 0u) << "populations differ where the forced slices are exact";
    EXPECT_GT(lost, 0u) << "the force was read outside the forced slices";
}

/// A coarse pulsatile tube with Bouzidi walls and a capsule: the launch and wall-stage
/// variants are compared on it.
const char* const coarse_capsule_tube = R"(
[channel]
radius_over_a0 = 2.5
length_over_a0 = 3.5
cells_per_a0 = 4
wall = "bouzidi"
[flow]
Re = 10.0
pulsation_frequency = 0.5
pulsation_amplitude = 1.0
[capsule]
Ca = 0.2
initial_radial_position = 0.3
initial_axial_position = 0.9
mesh_level = 2
[run]
t_star_end = 1.0
)";

/// Whether two runs' capsules (if any) have the same membrane nodes, bit for bit.
void expect_same_membrane(const Simulation<double>& a, const Simulation<double>& b,
                          const std::string& between)
{
    if (!a.capsule())
        return;
    const std::vector<Vec3> x = a.capsule()->positions(), y = b.capsule()->positions();
    std::size_t moved = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        moved += x[i].x != y[i].x || x[i].y != y[i].y || x[i].z != y[i].z;
    EXPECT_EQ(moved, 0u) << "membrane nodes differing between " << between;
}

/// Whether two runs hold the same populations and membrane nodes, bit for bit.
void expect_same_state(const Simulation<double>& a, const Simulation<double>& b,
                       const std::string& between)
{
    const std::vector<double> f = a.fluid().slab_populations();
    const std::vector<double> g = b.fluid().slab_populations();
    ASSERT_EQ(f.size(), g.size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
        differing += f[i] != g[i];
    EXPECT_EQ(differing, 0u) << "populations differing between " << between;
    expect_same_membrane(a, b, between);
}

TEST(Distributed, TilesAndOneThreadPerFluidCellGiveTheBoxLaunchBitwise)
{
    // The launches run the same cell update on the same cells: the tiles and the
    // fluid-cell list must cover every fluid cell of each slab (uneven slabs on 2 and 3
    // ranks; the coarse section is not a whole number of 8 x 4 tiles), place each at its
    // own x, y, z (Bouzidi links at the wall, the periodic end, the ghosts), and, with a
    // capsule, read the force field in the forced slices only. 120 steps move the
    // capsule's reach by a slice at least, so the forced range changes.
    io::Scene scene = io::parse_scene(coarse_capsule_tube, "launch.toml");
    scene.numerics.storage = lbm::PopulationStorage::box; // the launches are the box's
    Simulation<double> box(scene);
    for (int s = 0; s < 120; ++s)
        box.advance();
    for (const lbm::CellLaunch launch :
         {lbm::CellLaunch::tiles_16x2, lbm::CellLaunch::tiles_8x4, lbm::CellLaunch::fluid_cells}) {
        Simulation<double> other(scene);
        other.fluid().set_cell_launch(launch);
        for (int s = 0; s < 120; ++s)
            other.advance();
        expect_same_state(box, other,
                          "the box launch and launch " + std::to_string(static_cast<int>(launch)));
    }
}

TEST(Distributed, TheWallPassGivesTheRulesInTheFusedKernelBitwise)
{
    // The pass reads what the pull would read, with the same shift, and runs the same
    // rule: the populations and the membrane must not differ by a bit. Bouzidi links of
    // both branches and gaps at a coarse tube wall, the slab ends on 2 and 3 ranks and the
    // periodic end on one, the capsule's force field, and two mass corrections (steps 64
    // and 128: the pending shift read by the pass); then bounce-back with MRT.
    const std::string bounce_back_mrt = R"(
[channel]
radius_over_a0 = 2.5
length_over_a0 = 3.0
cells_per_a0 = 4
wall = "bounce-back"
[flow]
Re = 10.0
[numerics]
collision = "mrt"
[run]
t_star_end = 1.0
)";
    for (const std::string& text : {std::string(coarse_capsule_tube), bounce_back_mrt}) {
        // In the box (SparseStorageGivesTheBoxBitwise runs both stages in the sparse one).
        io::Scene scene = io::parse_scene(text, "wall_stage.toml");
        scene.numerics.storage = lbm::PopulationStorage::box;
        Simulation<double> fused(scene), separate(scene);
        separate.fluid().set_wall_stage(lbm::WallStage::separate);
        for (int s = 0; s < 130; ++s) {
            fused.advance();
            separate.advance();
        }
        expect_same_state(fused, separate,
                          "the wall stages, " + io::to_string(scene.channel.wall) + " walls");
    }
}

/// Whether two runs hold the same populations in every fluid cell (the storages differ in
/// what solid cells hold), the same velocity there and the same membrane nodes, bit for bit.
void expect_same_fluid(const Simulation<double>& a, const Simulation<double>& b,
                       const std::string& between)
{
    const geometry::WallLinks links = geometry::build_wall_links(a.fluid().channel());
    const std::size_t n_slice = links.kind.size();
    const std::vector<double> f = a.fluid().slab_populations();
    const std::vector<double> g = b.fluid().slab_populations();
    ASSERT_EQ(f.size(), g.size());
    std::size_t differing = 0, compared = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
        if (links.kind[i % n_slice] != 0) {
            differing += f[i] != g[i];
            ++compared;
        }
    EXPECT_GT(compared, 0u);
    EXPECT_EQ(differing, 0u) << "populations differing between " << between;
    const std::vector<double> u = a.fluid().velocity_to_host(), w = b.fluid().velocity_to_host();
    ASSERT_EQ(u.size(), w.size());
    differing = 0;
    for (std::size_t i = 0; i < u.size(); ++i)
        differing += u[i] != w[i];
    EXPECT_EQ(differing, 0u) << "velocities differing between " << between;
    expect_same_membrane(a, b, between);
}

TEST(Distributed, SparseStorageGivesTheBoxBitwise)
{
    // Only the runs of fluid cells of each row stored: the same pulls from other addresses.
    // The tube with a capsule (Bouzidi links of both branches at the wall, the force field
    // in the forced slices, the interpolation's velocity, a mass correction at step 64),
    // the uneven slabs on 2 and 3 ranks (the halo of the stored cells), the periodic end
    // on one; then with the wall pass; then plates (rows whole, periodic in x, moving
    // bounce-back walls).
    const std::string sheared_plates = R"(
[channel]
shape = "plates"
radius_over_a0 = 1.5
width_over_a0 = 1.25
length_over_a0 = 2.0
cells_per_a0 = 4
wall = "bounce-back"
[flow]
drive = "shear"
Re = 1.0
max_velocity = 0.02
[run]
t_star_end = 1.0
)";
    for (const std::string& text : {std::string(coarse_capsule_tube), sheared_plates})
        for (const lbm::WallStage stage : {lbm::WallStage::fused, lbm::WallStage::separate}) {
            io::Scene scene = io::parse_scene(text, "storage.toml");
            scene.numerics.storage = lbm::PopulationStorage::box;
            Simulation<double> box(scene);
            scene.numerics.storage = lbm::PopulationStorage::sparse;
            Simulation<double> sparse(scene);
            box.fluid().set_wall_stage(stage);
            sparse.fluid().set_wall_stage(stage);
            for (int s = 0; s < 120; ++s) {
                box.advance();
                sparse.advance();
            }
            expect_same_fluid(box, sparse,
                              "the box and the sparse storage, " + to_string(scene.channel.shape) +
                                  (stage == lbm::WallStage::separate ? ", wall pass" : ""));
        }
}

TEST(Distributed, Fp16sPopulationsFollowTheSingleRankRunInBothStoragesBitwise)
{
    // 16-bit populations (population_format.hpp) through the halo (2-byte faces), the box's
    // sector fill at 16 populations a sector, the sparse runs, the wall pass and a restart:
    // the fp32 arithmetic on the same stored bits gives the same bits on any number of
    // ranks, in either storage, and a restart continues a run bitwise (binary16 values are
    // exact in fp32, so the checkpoint's fp32 slab converts back to the stored bits).
    io::Scene scene =
        io::parse_scene(std::string(womersley_slices) + "[numerics]\nprecision = \"fp32\"\n"
                                                        "population_format = \"fp16s\"\n",
                        "fp16s.toml");
    std::vector<float> reference;
    for (const lbm::PopulationStorage storage :
         {lbm::PopulationStorage::box, lbm::PopulationStorage::sparse})
        for (const lbm::WallStage stage : {lbm::WallStage::fused, lbm::WallStage::separate}) {
            scene.numerics.storage = storage;
            const std::string label =
                io::to_string(storage) + (stage == lbm::WallStage::separate ? ", wall pass" : "");
            FluidSimulation<float> distributed(scene);
            FluidSimulation<float> alone(scene, false, parallel::Communicator::self());
            distributed.set_wall_stage(stage);
            alone.set_wall_stage(stage);
            for (int s = 0; s < 150; ++s) {
                distributed.advance();
                alone.advance();
            }
            FluidSimulation<float> restarted(scene);
            restarted.set_wall_stage(stage);
            restarted.restore(distributed.slab_populations(), distributed.step(),
                              distributed.target_mass());
            for (int s = 0; s < 150; ++s) {
                distributed.advance();
                alone.advance();
                restarted.advance();
            }
            const std::vector<float> mine = distributed.slab_populations(),
                                     again = restarted.slab_populations(),
                                     all = alone.slab_populations();
            const auto n_slice = static_cast<std::size_t>(alone.channel().nx) * alone.channel().ny;
            const auto nl = static_cast<std::size_t>(distributed.slabs().local_count());
            const auto begin = static_cast<std::size_t>(distributed.slabs().local_begin());
            const auto nz = static_cast<std::size_t>(alone.channel().nz);
            const geometry::WallLinks links = geometry::build_wall_links(alone.channel());
            std::size_t differing = 0, restart_differing = 0;
            for (std::size_t q = 0; q < 19; ++q)
                for (std::size_t c = 0; c < nl * n_slice; ++c) {
                    if (links.kind[c % n_slice] == 0)
                        continue; // the storages differ only in what solid cells hold
                    const float f = mine[q * nl * n_slice + c];
                    differing += f != all[q * nz * n_slice + begin * n_slice + c];
                    restart_differing += f != again[q * nl * n_slice + c];
                }
            EXPECT_EQ(differing, 0u) << "populations differing from one rank's, " << label;
            EXPECT_EQ(restart_differing, 0u) << "populations differing after a restart, " << label;
            if (reference.empty())
                reference = all;
            std::size_t storage_differing = 0;
            for (std::size_t i = 0; i < all.size(); ++i)
                storage_differing += links.kind[i % n_slice] != 0 && all[i] != reference[i];
            EXPECT_EQ(storage_differing, 0u) << "populations differing from the box's, " << label;
        }
}

TEST(Distributed, SparseStorageRestartsFromTheBoxsSlab)
{
    // A checkpoint holds the box layout: a sparse run restored from a box run's slab (and
    // its own) continues as the box run does.
    io::Scene scene = io::parse_scene(coarse_capsule_tube, "restart.toml");
    scene.capsule.reset();
    scene.numerics.storage = lbm::PopulationStorage::box;
    FluidSimulation<double> box(scene);
    for (int s = 0; s < 70; ++s)
        box.advance();
    scene.numerics.storage = lbm::PopulationStorage::sparse;
    FluidSimulation<double> sparse(scene);
    sparse.restore(box.slab_populations(), box.step(), box.target_mass());
    FluidSimulation<double> again(scene);
    again.restore(sparse.slab_populations(), sparse.step(), sparse.target_mass());
    for (int s = 0; s < 70; ++s) {
        box.advance();
        sparse.advance();
        again.advance();
    }
    const geometry::WallLinks links = geometry::build_wall_links(box.channel());
    const std::vector<double> f = box.slab_populations(), g = sparse.slab_populations(),
                              h = again.slab_populations();
    std::size_t differing = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
        if (links.kind[i % links.kind.size()] != 0)
            differing += (f[i] != g[i]) + (f[i] != h[i]);
    EXPECT_EQ(differing, 0u);
}

} // namespace
} // namespace capflow::app
