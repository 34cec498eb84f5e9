// Checkpoints on 1, 2 and 3 ranks: round trip in both write paths, bitwise restart,
// restart on another rank count, refusal of mismatched, truncated and corrupted files.
#include "capflow/app/checkpointing.hpp"
#include "capflow/core/error.hpp"
#include "capflow/io/checkpoint.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace capflow::app {
namespace {

const char* scene_text = R"(
[channel]
radius_over_a0 = 2.5
length_over_a0 = 10.0
cells_per_a0 = 4
[flow]
Re = 10.0
pulsation_frequency = 0.5
pulsation_amplitude = 2.0
[capsule]
Ca = 0.2
initial_radial_position = 0.3
initial_axial_position = 0.85
mesh_level = 2
[run]
t_star_end = 1.0
)";

std::string scratch(const std::string& name)
{
    const std::string dir =
        "checkpoint_test_" + std::to_string(parallel::Communicator::world().size());
    if (parallel::Communicator::world().is_root())
        std::filesystem::create_directories(dir);
    parallel::Communicator::world().barrier();
    return dir + "/" + name;
}

int scene_nx(const Simulation<double>& s)
{
    return s.fluid().channel().nx;
}
int scene_ny(const Simulation<double>& s)
{
    return s.fluid().channel().ny;
}

template <class Real>
void advance(Simulation<Real>& sim, int steps)
{
    for (int s = 0; s < steps; ++s)
        sim.advance();
}

TEST(Checkpoint, RoundTripInBothWritePaths)
{
    parallel::Communicator comm = parallel::Communicator::world();
    const io::Scene scene = io::parse_scene(scene_text, "c.toml");
    Simulation<double> sim(scene);
    advance(sim, 30);
    for (const io::CheckpointIo mode :
         {io::CheckpointIo::collective, io::CheckpointIo::through_root}) {
        const std::string path = scratch(mode == io::CheckpointIo::collective ? "a.h5" : "b.h5");
        io::CheckpointHeader h;
        h.step = sim.fluid().step();
        h.precision = "fp64";
        h.nx = sim.fluid().channel().nx;
        h.ny = sim.fluid().channel().ny;
        h.nz = sim.fluid().channel().nz;
        h.scene_text = scene.text;
        io::FluidSlab<double> slab{sim.fluid().slabs().local_begin(),
                                   sim.fluid().slabs().local_count(),
                                   sim.fluid().slab_populations()};
        io::MembraneState membrane;
        for (const Vec3& v : sim.capsule()->positions())
            membrane.positions.insert(membrane.positions.end(), {v.x, v.y, v.z});
        membrane.forces = membrane.positions;
        io::write_checkpoint(path, h, slab, membrane, comm, mode);
        io::FluidSlab<double> back{slab.z_begin, slab.nz_local, {}};
        io::MembraneState membrane_back;
        io::read_checkpoint(path, back, membrane_back, comm);
        EXPECT_EQ(back.populations, slab.populations);
        EXPECT_EQ(membrane_back.positions, membrane.positions);
        EXPECT_EQ(io::read_checkpoint_header(path, comm).step, 30);
    }
}

TEST(Checkpoint, RestartIsBitwiseAndWorksOnAnotherRankCount)
{
    // 60 steps straight against 30 + checkpoint + 30, on this rank count; and the same
    // checkpoint continued on one rank (Communicator::self). The fluid's mass sums are
    // per slice in global order and the capsule is owned by one rank, so all of these
    // are bitwise equal (the spreading adds in fixed point, in any order).
    const io::Scene scene = io::parse_scene(scene_text, "c.toml");
    const std::string path = scratch("restart.h5");
    Simulation<double> straight(scene);
    advance(straight, 60);
    {
        Simulation<double> first(scene);
        advance(first, 30);
        save_checkpoint(first, scene, path);
    }
    Simulation<double> resumed(scene);
    restore_checkpoint(resumed, scene, path);
    EXPECT_EQ(resumed.fluid().step(), 30);
    advance(resumed, 30);
    EXPECT_EQ(resumed.fluid().slab_populations(), straight.fluid().slab_populations());
    EXPECT_EQ(resumed.capsule()->positions().front().z, straight.capsule()->positions().front().z);

    // N ranks -> 1 rank: continue the checkpoint alone and compare this rank's slab.
    Simulation<double> alone(scene, parallel::Communicator::self());
    restore_checkpoint(alone, scene, path);
    advance(alone, 30);
    const std::vector<double> whole = alone.fluid().slab_populations();
    const std::vector<double> mine = straight.fluid().slab_populations();
    const auto n_slice = static_cast<std::size_t>(scene_nx(alone)) * scene_ny(alone);
    const auto nl = static_cast<std::size_t>(straight.fluid().slabs().local_count());
    const auto begin = static_cast<std::size_t>(straight.fluid().slabs().local_begin());
    const auto nz = static_cast<std::size_t>(alone.fluid().channel().nz);
    std::size_t differing = 0;
    for (std::size_t q = 0; q < 19; ++q)
        for (std::size_t c = 0; c < nl * n_slice; ++c)
            differing +=
                mine[q * nl * n_slice + c] != whole[q * nz * n_slice + begin * n_slice + c];
    EXPECT_EQ(differing, 0u);
    EXPECT_EQ(alone.capsule()->positions().back().x, straight.capsule()->positions().back().x);
}

TEST(Checkpoint, RefusesMismatchedCorruptedAndTruncatedFiles)
{
    parallel::Communicator comm = parallel::Communicator::world();
    const io::Scene scene = io::parse_scene(scene_text, "c.toml");
    const std::string path = scratch("good.h5");
    {
        Simulation<double> sim(scene);
        advance(sim, 5);
        save_checkpoint(sim, scene, path);
    }
    // Another Ca: the capsule's Gs differs, and the message says so.
    std::string other_text = scene_text;
    other_text.replace(other_text.find("Ca = 0.2"), 8, "Ca = 0.3");
    const io::Scene other = io::parse_scene(other_text, "other.toml");
    Simulation<double> sim(other);
    try {
        restore_checkpoint(sim, other, path);
        ADD_FAILURE() << "a checkpoint of another Ca was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("capsule.Gs"), std::string::npos) << e.what();
    }
    // Corrupted: one byte of the populations flipped. Truncated: the file cut short.
    const std::string corrupt = scratch("corrupt.h5"), truncated = scratch("truncated.h5");
    if (comm.is_root()) {
        std::filesystem::copy_file(path, corrupt,
                                   std::filesystem::copy_options::overwrite_existing);
        std::fstream f(corrupt, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(-20000, std::ios::end);
        char byte = 0;
        f.read(&byte, 1);
        f.seekp(-20000, std::ios::end);
        byte = static_cast<char>(byte ^ 0x10);
        f.write(&byte, 1);
        std::filesystem::copy_file(path, truncated,
                                   std::filesystem::copy_options::overwrite_existing);
        std::filesystem::resize_file(truncated, std::filesystem::file_size(path) / 2);
    }
    comm.barrier();
    Simulation<double> target(scene);
    EXPECT_THROW(restore_checkpoint(target, scene, corrupt), Error);
    EXPECT_THROW(restore_checkpoint(target, scene, truncated), Error);
}

} // namespace
} // namespace capflow::app
