#include "capflow/app/bench_baseline.hpp"
#include "capflow/app/commands.hpp"
#include "capflow/app/fluid_simulation.hpp"
#include "capflow/app/simulation.hpp"
#include "capflow/core/device_buffer.hpp"
#include "capflow/core/device_info.hpp"
#include "capflow/core/device_memory.hpp"
#include "capflow/core/error.hpp"
#include "capflow/core/stopwatch.hpp"
#include "capflow/membrane/mesh_ordering.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <vector>

namespace capflow::app {

namespace {

io::Scene bench_scene(const BenchOptions& o, const std::string& precision)
{
    io::Scene scene;
    scene.name = "bench";
    scene.channel.shape = geometry::parse_shape(o.shape);
    // One a0 is half the diameter: radius_over_a0 = 1, cells_per_a0 = D/2.
    if (o.diameter < 4 || o.diameter % 2 != 0)
        throw InputError("--diameter", "must be an even number of cells >= 4");
    scene.channel.cells_per_a0 = o.diameter / 2;
    scene.channel.radius_over_a0 = 1.0;
    scene.channel.length_over_a0 = static_cast<double>(o.length) / scene.channel.cells_per_a0;
    if (scene.channel.shape == geometry::Shape::plates)
        scene.channel.width_over_a0 = 2.0;
    scene.channel.wall =
        o.wall == "bouzidi" ? lbm::WallRuleKind::bouzidi : lbm::WallRuleKind::bounce_back;
    // The paper's Re = 10 at Vmax = 0.05: a realistic tau, steady drive.
    scene.flow.reynolds = 10.0;
    scene.flow.max_velocity = 0.05;
    scene.numerics.collision = o.collision == "bgk"   ? lbm::CollisionKind::bgk
                               : o.collision == "mrt" ? lbm::CollisionKind::mrt
                                                      : lbm::CollisionKind::trt;
    // fp16s: fp32 arithmetic, the populations stored in 16 bits.
    scene.numerics.precision = precision == "fp64" ? io::Precision::fp64 : io::Precision::fp32;
    if (precision == "fp16s")
        scene.numerics.population_format = lbm::PopulationFormat::fp16s;
    scene.run.t_star_end = 1.0;
    return scene;
}

/// A scene's arithmetic, or fp16s where its populations are stored in 16 bits.
std::string precision_label(const io::Scene& scene)
{
    if (scene.numerics.population_format == lbm::PopulationFormat::fp16s)
        return "fp16s";
    return io::to_string(scene.numerics.precision);
}

struct BenchResult {
    std::string kernel;
    std::string launch;     ///< box | tiles16 | tiles8 | fluid
    std::string wall_stage; ///< fused | separate
    std::string precision;
    double median_s = 0.0; ///< per step
    double mlups = 0.0;    ///< fluid cells
    double bytes_per_update = 0.0;
    double bandwidth = 0.0; ///< bytes/s
    long fluid_cells = 0;
    long cells = 0;
};

/// What the fused step runs over: the storage of the populations and, in the box, the
/// threads launched.
struct CellLayout {
    const char* name;
    lbm::PopulationStorage storage;
    lbm::CellLaunch launch;
};

constexpr CellLayout all_layouts[] = {
    {"box", lbm::PopulationStorage::box, lbm::CellLaunch::box},
    {"tiles16", lbm::PopulationStorage::box, lbm::CellLaunch::tiles_16x2},
    {"tiles8", lbm::PopulationStorage::box, lbm::CellLaunch::tiles_8x4},
    {"fluid", lbm::PopulationStorage::box, lbm::CellLaunch::fluid_cells},
    {"sparse", lbm::PopulationStorage::sparse, lbm::CellLaunch::box}};

template <class Real>
BenchResult time_kernel(const BenchOptions& o, io::Scene scene, bool generic,
                        const CellLayout& cells, lbm::WallStage stage)
{
    scene.numerics.storage = cells.storage;
    FluidSimulation<Real> sim(scene, generic);
    sim.set_cell_launch(cells.launch);
    sim.set_wall_stage(stage);
    for (int s = 0; s < o.warmup; ++s)
        sim.advance();
    Stopwatch watch;
    std::vector<double> per_step;
    for (int r = 0; r < o.repeats; ++r) {
        watch.start();
        for (int s = 0; s < o.steps; ++s)
            sim.advance();
        per_step.push_back(watch.stop() / o.steps);
    }
    std::sort(per_step.begin(), per_step.end());
    BenchResult result;
    result.kernel = generic ? "generic" : "specialised";
    result.launch = cells.name;
    result.wall_stage = stage == lbm::WallStage::separate ? "separate" : "fused";
    const bool fp16s = scene.numerics.population_format == lbm::PopulationFormat::fp16s;
    result.precision = fp16s ? "fp16s" : sizeof(Real) == 4 ? "fp32" : "fp64";
    result.median_s = per_step[per_step.size() / 2];
    result.fluid_cells = sim.n_fluid_cells();
    result.cells = static_cast<long>(sim.channel().nx) * sim.channel().ny * sim.channel().nz;
    result.mlups = 1e-6 * static_cast<double>(result.fluid_cells) / result.median_s;
    // Fewest bytes a fluid-cell update must move: 19 populations read and 19 written (2
    // bytes each in fp16s).
    // The slice tables stay in cache; cut links add their fraction and wall term (and
    // for Bouzidi one more population), counted here per fluid cell on average. The wall
    // pass moves more (its result written and read back): this stays the fused minimum,
    // so both stages are measured against one limit.
    const double links_per_cell =
        static_cast<double>(sim.n_links()) / static_cast<double>(result.fluid_cells);
    const double link_bytes = links_per_cell * 2.0 * sizeof(Real);
    const double population_bytes = fp16s ? 2.0 : static_cast<double>(sizeof(Real));
    result.bytes_per_update = 2.0 * 19.0 * population_bytes + link_bytes;
    result.bandwidth =
        result.bytes_per_update * static_cast<double>(result.fluid_cells) / result.median_s;
    return result;
}

/// The one wall stage a scene's step is timed with (--wall-stage fused | separate).
lbm::WallStage scene_wall_stage(const BenchOptions& o)
{
    if (o.wall_stage == "fused")
        return lbm::WallStage::fused;
    if (o.wall_stage == "separate")
        return lbm::WallStage::separate;
    throw InputError("--wall-stage", "is '" + o.wall_stage +
                                         "'; allowed with --scene: fused, separate (one run each)");
}

/// The one layout a scene's step is timed with (--cells box | tiles16 | tiles8 | fluid |
/// sparse).
CellLayout scene_cell_layout(const BenchOptions& o, const io::Scene& scene)
{
    const std::string cells = o.cells.empty() ? io::to_string(scene.numerics.storage) : o.cells;
    for (const CellLayout& layout : all_layouts)
        if (cells == layout.name)
            return layout;
    throw InputError("--cells", "is '" + o.cells +
                                    "'; allowed with --scene: box, tiles16, tiles8, fluid, "
                                    "sparse (one run each)");
}

/// Median seconds per call of `work` over o.repeats repeats of o.steps calls, each repeat
/// after `reset` (untimed).
template <class Work, class Reset>
double median_per_step(const BenchOptions& o, Work work, Reset reset)
{
    Stopwatch watch;
    std::vector<double> per_step;
    for (int r = 0; r < o.repeats; ++r) {
        reset();
        watch.start();
        for (int s = 0; s < o.steps; ++s)
            work();
        per_step.push_back(watch.stop() / o.steps);
    }
    std::sort(per_step.begin(), per_step.end());
    return per_step[per_step.size() / 2];
}

template <class Work>
double median_per_step(const BenchOptions& o, Work work)
{
    return median_per_step(o, work, [] {});
}

/// A chain's stages and the median of each one's time [s], in the order they run.
using StageTimes = std::vector<std::pair<std::string, double>>;

/// The capsule chain's stages while `work` runs steps.
template <class Real, class Work>
StageTimes chain_stages(const BenchOptions& o, Simulation<Real>& sim, Work work)
{
    StageClock clock;
    sim.capsule()->set_stage_clock(&clock);
    for (int s = 0; s < o.steps; ++s)
        work();
    clock.finish();
    sim.capsule()->set_stage_clock(nullptr);
    return clock.medians();
}

/// The stages of a scene's step timed apart: the whole step, the fluid alone and the
/// capsule's coupling alone (interpolation, advance, membrane forces, spreading).
template <class Real>
int bench_scene_stages(const BenchOptions& o, io::Scene scene, std::ostream& out,
                       std::ostream* json, BenchBaseline* baseline)
{
    const lbm::WallStage wall_stage = scene_wall_stage(o);
    const CellLayout layout = scene_cell_layout(o, scene);
    scene.numerics.storage = layout.storage;
    Simulation<Real> sim(scene);
    sim.fluid().set_wall_stage(wall_stage);
    sim.fluid().set_cell_launch(layout.launch);
    parallel::Communicator& comm = sim.fluid().communicator();
    // Timings are the slowest rank's (a step ends when every rank's does).
    const auto slowest = [&](double t) {
        return comm.max(t);
    };
    for (int s = 0; s < o.warmup; ++s)
        sim.advance();
    // The coupled steps first, both layouts and the default once more, while the capsule
    // is in the state the scene's flow gives it: the stages timed alone below advance the
    // capsule in a frozen flow (or the flow without it) and leave it elsewhere and
    // otherwise deformed, and the cost of spreading depends on how close its nodes lie.
    using ibm::CouplingLayout;
    const CouplingLayout other = ibm::default_coupling_layout == CouplingLayout::per_node
                                     ? CouplingLayout::per_stencil_cell
                                     : CouplingLayout::per_node;
    const auto slot = [](CouplingLayout l) {
        return l == CouplingLayout::per_node ? 0 : 1;
    };
    const double step = slowest(median_per_step(o, [&] { sim.advance(); }));
    double step_in[2] = {step, step}, step_again = step;
    if (sim.capsule()) {
        sim.capsule()->set_coupling_layout(other);
        step_in[slot(other)] = slowest(median_per_step(o, [&] { sim.advance(); }));
        sim.capsule()->set_coupling_layout(ibm::default_coupling_layout);
        step_again = slowest(median_per_step(o, [&] { sim.advance(); }));
    }
    // The capsule as the flow left it. The stages timed alone advance it in a frozen flow,
    // where it drifts from any state the coupled flow gives it and, over thousands of
    // steps, can blow up (fp64, Fig. 5: after 1,100 to 2,200); each such timing starts from here.
    std::vector<Vec3> flow_positions, flow_forces;
    if (sim.capsule()) {
        flow_positions = sim.capsule()->positions();
        flow_forces = sim.capsule()->forces();
    }
    const auto restore_capsule = [&] {
        if (sim.capsule())
            sim.capsule()->restore(flow_positions, flow_forces, sim.fluid());
    };
    // The chain's stages alone and beside the fluid.
    std::vector<std::pair<std::string, StageTimes>> chains;
    if (sim.capsule()) {
        chains.emplace_back("alone",
                            chain_stages(o, sim, [&] { sim.capsule()->advance(sim.fluid()); }));
        restore_capsule();
        chains.emplace_back("beside", chain_stages(o, sim, [&] { sim.advance(); }));
    }
    // The same step with the coupling queued before the fluid, not beside it.
    const double sequential =
        sim.capsule() ? slowest(median_per_step(o, [&] { sim.advance_in_sequence(); })) : step;
    const double fluid = slowest(median_per_step(o, [&] { sim.fluid().advance(); }));
    const auto capsule_alone = [&] {
        sim.capsule()->advance(sim.fluid());
    };
    const double capsule =
        sim.capsule() ? slowest(median_per_step(o, capsule_alone, restore_capsule)) : 0.0;
    double capsule_in[2] = {capsule, capsule};
    if (sim.capsule()) {
        sim.capsule()->set_coupling_layout(other);
        capsule_in[slot(other)] = slowest(median_per_step(o, capsule_alone, restore_capsule));
        sim.capsule()->set_coupling_layout(ibm::default_coupling_layout);
        // A timing of nodes that blew up is no timing of the chain.
        if (!std::isfinite(sim.capsule()->largest_value()))
            throw Error(fmt::format("bench: the capsule's nodes or forces became non-finite "
                                    "while timed in a frozen flow; lower --steps (now {})",
                                    o.steps));
    }
    const double halo = slowest(median_per_step(o, [&] { sim.fluid().exchange_halo(); }));
    const double mlups = 1e-6 * static_cast<double>(sim.fluid().n_fluid_cells()) / step;
    std::ostream null_stream(nullptr);
    std::ostream& shown = comm.is_root() ? out : null_stream;
    fmt::print(shown, "scene {} ({}) on {} rank(s): {} fluid cells{}; wall rules {}, {} launch\n",
               scene.name, precision_label(scene), comm.size(), sim.fluid().n_fluid_cells(),
               sim.capsule() ? fmt::format(", capsule of {} triangles",
                                           sim.capsule()->membrane().n_triangles())
                             : "",
               o.wall_stage, layout.name);
    fmt::print(shown, "{:<28} {:>12}\n", "stage", "ms per step");
    fmt::print(shown, "{:<28} {:>12.4f}   ({:.1f} MLUPS)\n", "full step", 1e3 * step, mlups);
    fmt::print(shown, "{:<28} {:>12.4f}\n", "fluid only", 1e3 * fluid);
    if (sim.capsule()) {
        fmt::print(shown, "{:<28} {:>12.4f}   (full step / fluid = {:.3f}; coupling {})\n",
                   "capsule stages", 1e3 * capsule, step / fluid,
                   ibm::to_string(ibm::default_coupling_layout));
        fmt::print(shown, "{:<28} {:>12.4f}   (/ fluid = {:.3f}; coupling not overlapped)\n",
                   "full step in sequence", 1e3 * sequential, sequential / fluid);
        fmt::print(shown, "{:<28} {:>12.4f}   (/ fluid = {:.3f})\n",
                   fmt::format("full step, {}", ibm::to_string(other)), 1e3 * step_in[slot(other)],
                   step_in[slot(other)] / fluid);
        fmt::print(shown,
                   "{:<28} {:>12.4f}   (the first full step's layout, timed after the "
                   "other: the order's effect)\n",
                   "full step again", 1e3 * step_again);
        fmt::print(shown, "{:<28} {:>12.4f}\n", fmt::format("capsule, {}", ibm::to_string(other)),
                   1e3 * capsule_in[slot(other)]);
    }
    if (!chains.empty()) {
        fmt::print(shown, "{:<32}", "chain stage [ms]");
        for (const auto& [label, times] : chains)
            fmt::print(shown, " {:>10}", label);
        fmt::print(shown, "\n");
        for (std::size_t k = 0; k < chains.front().second.size(); ++k) {
            fmt::print(shown, "{:<32}", chains.front().second[k].first);
            for (const auto& [label, times] : chains)
                fmt::print(shown, " {:>10.4f}", k < times.size() ? 1e3 * times[k].second : 0.0);
            fmt::print(shown, "\n");
        }
        fmt::print(shown, "{:<32}", "sum of the medians");
        for (const auto& [label, times] : chains) {
            double sum = 0.0;
            for (const auto& stage : times)
                sum += stage.second;
            fmt::print(shown, " {:>10.4f}", 1e3 * sum);
        }
        fmt::print(shown, "\n");
        if (json && comm.is_root())
            for (const auto& [label, times] : chains) {
                std::string stages;
                for (const auto& [name, t] : times)
                    stages += fmt::format("{}\"{}\": {:.6e}", stages.empty() ? "" : ", ", name, t);
                *json << fmt::format("{{\"device\": \"{}\", \"scene\": \"{}\", "
                                     "\"precision\": \"{}\", \"ranks\": {}, \"chain\": \"{}\", "
                                     "\"stages_s\": {{{}}}}}\n",
                                     query_device().name, scene.name, precision_label(scene),
                                     comm.size(), label, stages);
            }
    }
    fmt::print(shown, "{:<28} {:>12.4f}   ({:.0f} bytes sent per rank per step)\n",
               "halo exchange alone", 1e3 * halo, sim.fluid().halo_bytes());
    if (sim.capsule()) {
        // The force assembly in the icosphere's node order and in METIS's.
        const membrane::Membrane& reference = sim.capsule()->membrane();
        const auto assembly_time = [&](const membrane::TriangleMesh& mesh) {
            membrane::Membrane m(mesh, reference.parameters());
            std::vector<Vec3> x = mesh.nodes;
            for (Vec3& v : x)
                v = Vec3{1.05 * v.x, 0.97 * v.y, v.z};
            DeviceBuffer<Vec3> xd(x), fd(x.size());
            return slowest(median_per_step(o, [&] { m.compute_forces(xd.data(), fd.data()); }));
        };
        fmt::print(shown, "{:<28} {:>12.4f}\n", "membrane forces (icosphere)",
                   1e3 * assembly_time(reference.mesh()));
        if (membrane::metis_available())
            fmt::print(shown, "{:<28} {:>12.4f}\n", "membrane forces (METIS)",
                       1e3 * assembly_time(membrane::reorder_nodes(
                                 reference.mesh(), membrane::metis_node_order(reference.mesh()))));
    }
    const std::string device = query_device().name;
    if (json && comm.is_root())
        *json << fmt::format(
            "{{\"device\": \"{}\", \"scene\": \"{}\", \"precision\": \"{}\", "
            "\"fluid_cells\": {}, \"ranks\": {}, \"step_s\": {:.6e}, "
            "\"sequential_step_s\": {:.6e}, "
            "\"fluid_s\": {:.6e}, \"capsule_s\": {:.6e}, \"halo_s\": {:.6e}, "
            "\"halo_bytes\": {:.0f}, \"mlups\": {:.2f}, "
            "\"coupling_layout\": \"{}\", \"wall_stage\": \"{}\", "
            "\"launch\": \"{}\", "
            "\"step_per_node_s\": {:.6e}, \"capsule_per_node_s\": {:.6e}, "
            "\"step_per_stencil_cell_s\": {:.6e}, \"step_again_s\": {:.6e}, "
            "\"capsule_per_stencil_cell_s\": {:.6e}}}\n",
            device, scene.name, precision_label(scene), sim.fluid().n_fluid_cells(), comm.size(),
            step, sequential, fluid, capsule, halo, sim.fluid().halo_bytes(), mlups,
            ibm::to_string(ibm::default_coupling_layout), o.wall_stage, layout.name, step_in[0],
            capsule_in[0], step_in[1], step_again, capsule_in[1]);
    if (baseline) {
        BenchKey key{{"device", device},
                     {"scene", scene.name},
                     {"precision", precision_label(scene)},
                     {"ranks", std::to_string(comm.size())},
                     {"wall_stage", o.wall_stage}};
        baseline->compare(key, "step_s", step, false, shown);
    }
    return baseline && baseline->n_regressions() > 0 ? exit_regression : exit_done;
}

/// The device's copy rate [B/s, read + write], the roofline's limit where --peak-bandwidth
/// is not given: a device-to-device copy (cudaMemcpy on the GPU, memcpy on the CPU) of
/// 512 MiB, beyond any cache (an H100's L2 holds 50 MB), the median of five after two
/// warm-ups. Issue 6 states the H100's limit as 2.99 TB/s measured this way; an H200
/// copies at ~4.28 TB/s, so a fixed default would misstate every other card's ratio. On
/// the CPU memcpy runs on one thread, below what the OpenMP kernel's threads together
/// draw on a many-core socket: there the ratio is an upper bound.
double measured_copy_bandwidth()
{
    const std::size_t bytes = std::size_t{512} << 20;
    DeviceBuffer<unsigned char> from(bytes), to(bytes);
    Stopwatch watch;
    std::vector<double> seconds;
    for (int i = 0; i < 7; ++i) {
        watch.start();
        memory::copy_on_device(to.data(), from.data(), bytes);
        const double s = watch.stop();
        if (i >= 2)
            seconds.push_back(s);
    }
    std::sort(seconds.begin(), seconds.end());
    return 2.0 * static_cast<double>(bytes) / seconds[seconds.size() / 2];
}

} // namespace

int bench(const BenchOptions& o, std::ostream& out)
{
    if (o.peak_bandwidth < 0.0)
        throw InputError("--peak-bandwidth",
                         fmt::format("is {:g} B/s; allowed: > 0, or 0 to measure the "
                                     "device's copy rate",
                                     o.peak_bandwidth));
    std::optional<BenchBaseline> baseline;
    if (!o.check.empty())
        baseline.emplace(o.check, o.check_tolerance);
    BenchBaseline* check = baseline ? &*baseline : nullptr;
    if (!o.scene.empty()) {
        const io::Scene scene = io::read_scene(o.scene);
        std::ofstream json;
        if (!o.json.empty())
            json.open(o.json, std::ios::app);
        if (parallel::Communicator::world().is_root())
            fmt::print(out, "device: {} ({})\n", query_device().name, query_device().backend);
        return scene.numerics.precision == io::Precision::fp32
                   ? bench_scene_stages<float>(o, scene, out, json ? &json : nullptr, check)
                   : bench_scene_stages<double>(o, scene, out, json ? &json : nullptr, check);
    }
    const DeviceInfo device = query_device();
    std::vector<std::string> precisions;
    for (const char* precision : {"fp32", "fp16s", "fp64"}) {
        const bool in_both = precision != std::string("fp16s");
        if (o.precision == precision || o.precision == "all" || (o.precision == "both" && in_both))
            precisions.push_back(precision);
    }
    std::vector<bool> kernels;
    if (o.kernel == "both" || o.kernel == "specialised")
        kernels.push_back(false);
    if (o.kernel == "both" || o.kernel == "generic")
        kernels.push_back(true);
    std::vector<CellLayout> launches;
    for (const CellLayout& layout : all_layouts) {
        const std::string name = layout.name;
        const bool in_both = name == "box" || name == "sparse";
        const std::string cells = o.cells.empty() ? "box" : o.cells;
        if (cells == name || cells == "all" || (cells == "both" && in_both))
            launches.push_back(layout);
    }
    if (precisions.empty())
        throw InputError("--precision", "is '" + o.precision +
                                            "'; allowed: fp32, fp64, fp16s (fp32 arithmetic, "
                                            "16-bit populations), both (fp32 and fp64), all");
    if (kernels.empty())
        throw InputError("--kernel", "is '" + o.kernel + "'; allowed: specialised, generic, both");
    if (launches.empty())
        throw InputError("--cells", "is '" + o.cells +
                                        "'; allowed: box, tiles16, tiles8, fluid, sparse, "
                                        "both (box and sparse), all");
    std::vector<lbm::WallStage> stages;
    if (o.wall_stage == "both" || o.wall_stage == "fused")
        stages.push_back(lbm::WallStage::fused);
    if (o.wall_stage == "both" || o.wall_stage == "separate")
        stages.push_back(lbm::WallStage::separate);
    if (stages.empty())
        throw InputError("--wall-stage",
                         "is '" + o.wall_stage + "'; allowed: fused, separate, both");

    std::ofstream json;
    if (!o.json.empty())
        json.open(o.json, std::ios::app);
    const bool measure_peak = o.peak_bandwidth == 0.0;
    const double peak_bandwidth = measure_peak ? measured_copy_bandwidth() : o.peak_bandwidth;
    fmt::print(out, "device: {} ({})\n", device.name, device.backend);
    fmt::print(out, "bandwidth limit: {:.1f} GB/s read + write ({})\n", 1e-9 * peak_bandwidth,
               measure_peak ? "the device-to-device copy, measured now" : "--peak-bandwidth");
    fmt::print(out, "lattice: {} D = {} cells, L = {} cells; {} collision, {} walls\n", o.shape,
               o.diameter, o.length, o.collision, o.wall);
    fmt::print(out, "{:<12} {:<7} {:<9} {:<5} {:>12} {:>10} {:>8} {:>10} {:>8}\n", "kernel",
               "cells", "walls", "prec", "step [ms]", "MLUPS", "B/cell", "GB/s", "of peak");
    for (const std::string& precision : precisions)
        for (const bool generic : kernels)
            for (const CellLayout& cells : launches)
                for (const lbm::WallStage stage : stages) {
                    const io::Scene scene = bench_scene(o, precision);
                    const BenchResult r = precision == "fp64"
                                              ? time_kernel<double>(o, scene, generic, cells, stage)
                                              : time_kernel<float>(o, scene, generic, cells, stage);
                    const double ratio = r.bandwidth / peak_bandwidth;
                    fmt::print(out,
                               "{:<12} {:<7} {:<9} {:<5} {:>12.4f} {:>10.1f} {:>8.1f} {:>10.1f} "
                               "{:>7.1f}%\n",
                               r.kernel, r.launch, r.wall_stage, r.precision, 1e3 * r.median_s,
                               r.mlups, r.bytes_per_update, 1e-9 * r.bandwidth, 100.0 * ratio);
                    if (json)
                        json << fmt::format(
                            "{{\"device\": \"{}\", \"shape\": \"{}\", \"diameter\": {}, "
                            "\"length\": {}, \"collision\": \"{}\", \"wall\": \"{}\", "
                            "\"kernel\": \"{}\", \"launch\": \"{}\", \"wall_stage\": \"{}\", "
                            "\"precision\": \"{}\", "
                            "\"cells\": {}, \"fluid_cells\": {}, \"median_step_s\": {:.6e}, "
                            "\"mlups\": {:.2f}, \"bytes_per_update\": {:.2f}, "
                            "\"bandwidth_gbs\": {:.2f}, \"fraction_of_peak\": {:.4f}, "
                            "\"peak_bandwidth_gbs\": {:.2f}}}\n",
                            device.name, o.shape, o.diameter, o.length, o.collision, o.wall,
                            r.kernel, r.launch, r.wall_stage, r.precision, r.cells, r.fluid_cells,
                            r.median_s, r.mlups, r.bytes_per_update, 1e-9 * r.bandwidth, ratio,
                            1e-9 * peak_bandwidth);
                    if (check) {
                        BenchKey key{{"device", device.name},
                                     {"shape", o.shape},
                                     {"diameter", std::to_string(o.diameter)},
                                     {"length", std::to_string(o.length)},
                                     {"collision", o.collision},
                                     {"wall", o.wall},
                                     {"kernel", r.kernel},
                                     {"launch", r.launch},
                                     {"precision", r.precision},
                                     {"wall_stage", r.wall_stage}};
                        check->compare(key, "mlups", r.mlups, true, out);
                    }
                }
    return check && check->n_regressions() > 0 ? exit_regression : exit_done;
}

} // namespace capflow::app
