// The capflow command: run, check, info, bench.

#include "capflow/app/commands.hpp"
#include "capflow/core/device_info.hpp"
#include "capflow/core/error.hpp"
#include "capflow/io/scene.hpp"

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <iostream>

#if defined(CAPFLOW_USE_MPI)
#include <mpi.h>
#endif

namespace {

/// MPI for the whole process; a single-rank run needs no mpirun (singleton start).
class MpiSession {
public:
    MpiSession(int& argc, char**& argv)
    {
#if defined(CAPFLOW_USE_MPI)
        MPI_Init(&argc, &argv);
        MPI_Comm_size(MPI_COMM_WORLD, &m_size);
        MPI_Comm local;
        MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
        MPI_Comm_rank(local, &m_local_rank);
        MPI_Comm_free(&local);
#else
        (void)argc;
        (void)argv;
#endif
    }
    ~MpiSession()
    {
#if defined(CAPFLOW_USE_MPI)
        MPI_Finalize();
#endif
    }
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
    int size() const
    {
        return m_size;
    }
    int local_rank() const
    {
        return m_local_rank;
    }

private:
    int m_size = 1;
    int m_local_rank = 0;
};

} // namespace

int main(int argc, char** argv)
{
    MpiSession mpi(argc, argv);
    CLI::App cli{"capflow: capsules in steady and pulsatile channel flow (lattice Boltzmann)"};
    cli.require_subcommand(1);

    std::string scene_path, out_dir = "out";
    auto* run = cli.add_subcommand("run", "run a scene");
    run->add_option("scene", scene_path, "scene file (TOML)")->required();
    run->add_option("--out", out_dir, "output folder (default: out)");
    std::string restart;
    run->add_option("--restart", restart,
                    "continue from a checkpoint file, or 'latest' (newest in OUT/checkpoints)");
    std::string checkpoint_path;
    auto* verify = cli.add_subcommand("verify", "check a checkpoint file (header, checksums)");
    verify->add_option("checkpoint", checkpoint_path, "checkpoint file (HDF5)")->required();

    auto* check = cli.add_subcommand("check", "print derived lattice parameters and stages");
    check->add_option("scene", scene_path, "scene file (TOML)")->required();

    cli.add_subcommand("info", "print the build and the device");

    capflow::app::BenchOptions bench_options;
    auto* bench = cli.add_subcommand("bench", "time the fused fluid kernel");
    bench->add_option("--shape", bench_options.shape, "tube | duct | plates");
    bench->add_option("--diameter", bench_options.diameter, "cells across (even)");
    bench->add_option("--length", bench_options.length, "cells along z");
    bench->add_option(
        "--precision", bench_options.precision,
        "fp32 | fp64 | fp16s (fp32 arithmetic, 16-bit populations) | both (fp32, fp64) | all");
    bench->add_option("--collision", bench_options.collision, "bgk | trt | mrt");
    bench->add_option("--wall", bench_options.wall, "bounce-back | bouzidi");
    bench->add_option("--kernel", bench_options.kernel, "specialised | generic | both");
    bench->add_option("--cells", bench_options.cells,
                      "cells stored and threads launched: box (every cell stored, a warp a "
                      "row), tiles16 or tiles8 (a warp 16 x 2 or 8 x 4 cells of the section), "
                      "fluid (a thread per fluid cell), sparse (only the rows' runs of fluid "
                      "cells stored, a thread each), both (box and sparse), all; default box, "
                      "with --scene the scene's numerics.storage");
    bench->add_option("--wall-stage", bench_options.wall_stage,
                      "wall rules in the fused kernel, in a pass over the cut links before it "
                      "(separate), or both");
    bench->add_option("--steps", bench_options.steps, "steps per timed repeat");
    bench->add_option("--repeats", bench_options.repeats, "timed repeats (median reported)");
    bench->add_option("--warmup", bench_options.warmup, "untimed steps first");
    bench->add_option("--peak-bandwidth", bench_options.peak_bandwidth,
                      "copy bandwidth in bytes/s (read + write) for the roofline ratio; "
                      "default: measured first, a device-to-device copy of 2 x 512 MiB");
    bench->add_option("--json", bench_options.json, "append results as JSON lines to this file");
    bench->add_option("--scene", bench_options.scene,
                      "time the stages of a scene's step (fluid, capsule) instead");
    bench->add_option("--check", bench_options.check,
                      "compare with a baseline (an earlier --json file); exit 5 if slower");
    bench->add_option("--check-tolerance", bench_options.check_tolerance,
                      "allowed loss against the baseline (fraction, default 0.05)");

    CLI11_PARSE(cli, argc, argv);

    try {
        capflow::select_device(mpi.local_rank());
        if (*run)
            return capflow::app::run_scene(capflow::io::read_scene(scene_path), out_dir, restart,
                                           std::cout);
        if (*verify)
            return capflow::app::verify_checkpoint(checkpoint_path, std::cout);
        if (*check)
            return capflow::app::check_scene(capflow::io::read_scene(scene_path), std::cout);
        if (*bench)
            return capflow::app::bench(bench_options, std::cout);
        return capflow::app::print_info(std::cout);
    } catch (const capflow::InputError& e) {
        std::cerr << "capflow: bad input: " << e.what() << "\n";
        return capflow::app::exit_bad_input;
    } catch (const std::exception& e) {
        std::cerr << "capflow: error: " << e.what() << "\n";
        return 1;
    }
}
