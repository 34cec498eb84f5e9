#include "capflow/analysis/trajectory.hpp"
#include "capflow/app/checkpointing.hpp"
#include "capflow/app/commands.hpp"
#include "capflow/app/simulation.hpp"
#include "capflow/core/device_info.hpp"
#include "capflow/core/device_memory.hpp"
#include "capflow/core/error.hpp"
#include "capflow/io/checkpoint.hpp"
#include "capflow/io/snapshot.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <vector>

namespace capflow::app {

namespace {

std::string json_string(const std::string& text)
{
    std::string out = "\"";
    for (const char c : text) {
        if (c == '"' || c == '\\')
            out += '\\';
        if (c == '\n') {
            out += "\\n";
            continue;
        }
        out += c;
    }
    return out + "\"";
}

std::string json_number(double value)
{
    return std::isfinite(value) ? fmt::format("{:.10g}", value) : "null";
}

/// The shortest text that reads back as the same double: a restarted run's summary
/// analyses the rows before the restart from timeseries.csv, exactly as the run that
/// never stopped analyses them from memory.
std::string csv_number(double value)
{
    return std::isfinite(value) ? fmt::format("{}", value) : "nan";
}

void print_parameters(const io::Scene& scene, const io::LatticeUnits& u,
                      const geometry::Channel& channel, std::ostream& out)
{
    fmt::print(out, "scene            {}\n", scene.name);
    fmt::print(out, "lattice          {} x {} x {} ({} cells; {} cells per a0, H = {:.4g} cells)\n",
               channel.nx, channel.ny, channel.nz,
               static_cast<long>(channel.nx) * channel.ny * channel.nz, u.a0, u.half_width);
    fmt::print(out, "viscosity        nu = {:.6g}, tau = {:.6g}\n", u.viscosity, u.tau);
    fmt::print(out, "velocity         Vmax = {:.6g}, peak bound {:.6g} (Mach {:.3g})\n",
               u.max_velocity, u.peak_velocity, u.mach);
    fmt::print(out, "shear rate       {:.6g} per step, {:.6g} steps per unit t*\n", u.shear_rate,
               u.steps_per_t_star);
    if (u.body_force0 > 0.0)
        fmt::print(out, "body force       F0 = {:.6g} (dp0/dz = -F0)\n", u.body_force0);
    if (u.pulsatile())
        fmt::print(out,
                   "pulsation        A = {:.4g}, omega = {:.6g} per step, {:.1f} steps per "
                   "period, Womersley alpha = {:.4g}\n",
                   u.amplitude, u.omega, 2.0 * std::numbers::pi / u.omega, u.womersley);
    if (scene.capsule)
        fmt::print(out,
                   "capsule          Ca = {:.6g}: Gs = {:.6g}, k_b = {:.6g}, k_v = {:.6g} "
                   "(lattice units), r_c0/R = {:.4g}\n",
                   scene.capsule->capillary, u.shear_modulus, u.bending_modulus, u.volume_stiffness,
                   scene.capsule->initial_radial_position);
    if (scene.capsule)
        fmt::print(out,
                   "membrane         Ks = {:.4g} (lattice units), edges of about {:.3g} cells\n",
                   u.area_modulus, u.mesh_spacing);
    fmt::print(out, "run              {} steps to t* = {:.6g}, sample every {} steps\n", u.n_steps,
               scene.run.t_star_end, u.sample_interval);
    for (const std::string& caution : u.cautions)
        fmt::print(out, "caution          {}\n", caution);
}

void print_stages(const std::vector<std::string>& stages, std::ostream& out)
{
    fmt::print(out, "active stages:\n");
    for (const auto& stage : stages)
        fmt::print(out, "  - {}\n", stage);
}

/// Phase lag (degrees) and amplitude ratio of the flow rate against the exact one over
/// the last whole period of the samples; NaN where the run is shorter than a period.
struct PeriodComparison {
    double phase_lag_deg = std::nan("");
    double amplitude_ratio = std::nan("");
    double l2_error_max = std::nan("");
    double l2_error_mean = std::nan("");
};

PeriodComparison compare_last_period(const std::vector<FlowSample>& samples,
                                     const io::LatticeUnits& u)
{
    PeriodComparison c;
    if (samples.empty())
        return c;
    const double period = u.pulsatile() ? 2.0 * std::numbers::pi / u.omega : 0.0;
    const double t_end = static_cast<double>(samples.back().step);
    std::vector<double> t, q, qe;
    double sum = 0.0, worst = 0.0;
    for (const FlowSample& s : samples)
        if (u.pulsatile() ? s.step >= t_end - period : &s == &samples.back()) {
            t.push_back(static_cast<double>(s.step));
            q.push_back(s.flow_rate);
            qe.push_back(s.flow_rate_exact);
            sum += s.l2_error;
            worst = std::max(worst, s.l2_error);
        }
    c.l2_error_mean = sum / static_cast<double>(t.size());
    c.l2_error_max = worst;
    if (u.pulsatile() && t_end >= period && t.size() >= 8 && std::isfinite(qe.front())) {
        const auto h =
            analysis::first_harmonic(t.data(), q.data(), static_cast<int>(t.size()), u.omega);
        const auto he =
            analysis::first_harmonic(t.data(), qe.data(), static_cast<int>(t.size()), u.omega);
        double lag = (he.phase - h.phase) * 180.0 / std::numbers::pi;
        lag = std::remainder(lag, 360.0);
        c.phase_lag_deg = lag;
        c.amplitude_ratio = h.amplitude / he.amplitude;
    }
    return c;
}

/// The trajectory analysis of summary.json (the paper's observables):
/// - the fit r* = C2 exp(-C1 t*) over the approach to the axis, from t* = 0 until r*
///   first falls below one lattice cell (ln r* is noise there), as in the paper's Fig. 2;
/// - the focusing time T: the first t* with the centroid within one cell of the axis;
/// - over the last two periods (pulsatile) or the last quarter of the run (steady):
///   mean and standard deviation of r*, and the dominant frequency of r*(t*) by DFT;
/// - the largest volume and area errors and the time means of D12 and T_iso.
std::string capsule_summary(const io::Scene& scene, const io::LatticeUnits& u,
                            const std::vector<double>& t, const std::vector<CapsuleSample>& c)
{
    std::vector<double> r;
    double worst_volume = 0.0, worst_area = 0.0;
    for (const CapsuleSample& s : c) {
        r.push_back(s.r_over_R);
        worst_volume = std::max(worst_volume, std::abs(s.volume_error));
        worst_area = std::max(worst_area, std::abs(s.area_error));
    }
    const double one_cell = 1.0 / u.half_width;
    const double focus = analysis::focusing_time(t, r, one_cell);
    const double t_end = t.empty() ? 0.0 : t.back();
    const analysis::ExponentialFit fit =
        analysis::fit_exponential(t, r, 0.0, focus > 0.0 ? focus : t_end, one_cell);
    const double period = u.pulsatile() ? 1.0 / scene.flow.pulsation_frequency : 0.0;
    const double window_begin = u.pulsatile() ? t_end - 2.0 * period : 0.75 * t_end;
    const analysis::WindowStats w = analysis::window_stats(t, r, window_begin);
    double d12 = 0.0, t_iso = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (t[i] >= window_begin) {
            d12 += c[i].d12;
            t_iso += c[i].t_iso_mean;
            ++n;
        }
    return fmt::format(
        "{{\"fit_c1\": {}, \"fit_c2\": {}, \"fit_rms_log_residual\": {}, \"fit_points\": {}, "
        "\"focusing_time\": {}, \"window_t_star_begin\": {}, \"r_mean\": {}, \"r_sd\": {}, "
        "\"r_dominant_frequency\": {}, \"D12_mean\": {}, \"T_iso_mean\": {}, "
        "\"max_volume_error\": {}, \"max_area_error\": {}}}",
        json_number(fit.c1), json_number(fit.c2), json_number(fit.rms_log_residual), fit.n_points,
        json_number(focus), json_number(window_begin), json_number(w.mean),
        json_number(w.standard_deviation), json_number(w.dominant_frequency),
        json_number(n ? d12 / n : 0.0), json_number(n ? t_iso / n : 0.0), json_number(worst_volume),
        json_number(worst_area));
}

/// Steps between two checks that every membrane node is inside the channel, and that no
/// rank received a stop signal.
constexpr long capsule_check_interval = 16;

/// Set by SIGTERM, SIGUSR1 (Slurm's warning) and SIGINT: finish the step, checkpoint, exit 4.
volatile std::sig_atomic_t stop_requested = 0;
extern "C" void request_stop(int)
{
    stop_requested = 1;
}

/// Rows of a CSV file as maps from the header's names to numbers.
std::vector<std::map<std::string, double>> read_csv(const std::string& path)
{
    std::vector<std::map<std::string, double>> rows;
    std::ifstream in(path);
    std::string line;
    if (!std::getline(in, line))
        return rows;
    std::vector<std::string> names;
    std::stringstream header(line);
    for (std::string name; std::getline(header, name, ',');)
        names.push_back(name);
    while (std::getline(in, line)) {
        std::stringstream fields(line);
        std::map<std::string, double> row;
        std::string field;
        for (std::size_t i = 0; i < names.size() && std::getline(fields, field, ','); ++i)
            row[names[i]] = field == "nan" ? std::nan("") : std::stod(field);
        rows.push_back(row);
    }
    return rows;
}

/// Keeps the lines of a CSV file whose first column `key` is <= limit (a restart drops
/// what a run wrote after its checkpoint); returns the kept text.
std::string rows_up_to(const std::string& path, const std::string& key, double limit)
{
    std::ifstream in(path);
    std::string line, kept;
    if (!std::getline(in, line))
        return kept;
    kept = line + "\n";
    const auto rows = read_csv(path);
    std::size_t i = 0;
    while (std::getline(in, line)) {
        if (i < rows.size() && rows[i].count(key) && rows[i].at(key) <= limit)
            kept += line + "\n";
        ++i;
    }
    return kept;
}

template <class Real>
int run_with(const io::Scene& scene, const std::string& out_dir, const std::string& restart,
             std::ostream& root_log)
{
    Simulation<Real> simulation(scene);
    FluidSimulation<Real>& sim = simulation.fluid();
    // Every rank steps; rank 0 alone writes the log and the files.
    const bool root = sim.communicator().is_root();
    std::ostream null_stream(nullptr);
    std::ostream& log = root ? root_log : null_stream;
    const CapsuleStage<Real>* capsule = simulation.capsule();
    const std::vector<std::string> stages = simulation.stages();
    const io::LatticeUnits& u = sim.units();
    print_parameters(scene, u, sim.channel(), log);
    print_stages(stages, log);

    const std::string checkpoint_dir = out_dir + "/checkpoints";
#if defined(CAPFLOW_USE_HDF5)
    std::string restart_file = restart;
    if (restart == "latest") {
        restart_file = io::latest_checkpoint(checkpoint_dir);
        if (restart_file.empty())
            throw InputError("--restart", "no checkpoint in " + checkpoint_dir);
    }
    if (!restart_file.empty()) {
        restore_checkpoint(simulation, scene, restart_file);
        fmt::print(log, "restarted from {} at step {} (t* = {:.6g})\n", restart_file, sim.step(),
                   sim.t_star());
    }
#else
    if (!restart.empty())
        throw InputError("--restart", "restarts need a build with HDF5");
    if (scene.run.checkpoint_every > 0.0)
        throw InputError("run.checkpoint_every", "checkpoints need a build with HDF5");
#endif
    const long first_step = sim.step();

    // A restart keeps the rows written up to its checkpoint and continues them.
    std::string kept_timeseries, kept_profiles;
    std::vector<std::map<std::string, double>> kept_rows;
    if (root && first_step > 0) {
        kept_timeseries =
            rows_up_to(out_dir + "/timeseries.csv", "step", static_cast<double>(first_step) - 0.5);
        kept_profiles =
            rows_up_to(out_dir + "/profiles.csv", "t_star", sim.t_star() * (1.0 - 1e-12) - 1e-12);
        kept_rows = read_csv(out_dir + "/timeseries.csv");
    }
    std::ofstream timeseries, profiles;
    double cannot_write = 0.0;
    if (root) {
        std::error_code ignored;
        std::filesystem::create_directories(checkpoint_dir, ignored);
        // Unfinished writes of a killed run: never valid, never renamed.
        for (const auto& entry : std::filesystem::directory_iterator(checkpoint_dir, ignored))
            if (entry.path().extension() == ".tmp")
                std::filesystem::remove(entry.path(), ignored);
        timeseries.open(out_dir + "/timeseries.csv");
        profiles.open(out_dir + "/profiles.csv");
        cannot_write = !timeseries || !profiles ? 1.0 : 0.0;
    }
    if (sim.communicator().max(cannot_write) > 0.0)
        throw Error("cannot write into the output folder '" + out_dir + "'");
    if (!kept_timeseries.empty()) {
        timeseries << kept_timeseries;
        profiles << kept_profiles;
    } else {
        timeseries << "step,t_star,dpdz_star,flow_rate,flow_rate_exact,centreline_velocity,"
                      "centreline_velocity_exact,l2_error";
        if (capsule)
            timeseries << ",r_c_over_R,x_c_over_R,y_c_over_R,z_c_over_D,D12,D_shear_plane,"
                          "T_iso_mean,T_iso_max,volume_error,area_error";
        timeseries << "\n";
        profiles << "t_star,r_over_R,u_z_over_Vmax,exact\n";
    }

    std::vector<FlowSample> samples;
    std::vector<CapsuleSample> capsule_samples;
    std::vector<double> sample_times;
    // The samples before a restart, for the summary's analysis.
    for (const auto& row : kept_rows) {
        if (row.at("step") >= static_cast<double>(first_step))
            break;
        FlowSample f;
        f.step = std::lround(row.at("step"));
        f.t_star = row.at("t_star");
        f.flow_rate = row.at("flow_rate");
        f.flow_rate_exact = row.at("flow_rate_exact");
        f.l2_error = row.at("l2_error");
        samples.push_back(f);
        sample_times.push_back(f.t_star);
        if (capsule && row.count("r_c_over_R")) {
            CapsuleSample c;
            c.r_over_R = row.at("r_c_over_R");
            c.d12 = row.at("D12");
            c.t_iso_mean = row.at("T_iso_mean");
            c.volume_error = row.at("volume_error");
            c.area_error = row.at("area_error");
            capsule_samples.push_back(c);
        }
    }
    const auto write_sample = [&] {
        const FlowSample s = sim.sample();
        if (!std::isfinite(s.max_velocity) || s.max_velocity > 0.5) {
            fmt::print(log,
                       "error: numerical blow-up in the fluid at step {} (t* = {:.6g}): lattice "
                       "velocity {} at cell ({}, {}, {}) (allowed below 0.5); the run stops\n",
                       s.step, s.t_star, s.max_velocity, s.max_velocity_cell[0],
                       s.max_velocity_cell[1], s.max_velocity_cell[2]);
            return false;
        }
        if (capsule) {
            if (!std::isfinite(capsule->largest_value())) {
                fmt::print(log,
                           "error: numerical blow-up at step {} (t* = {:.6g}): a membrane node "
                           "position or force is not finite; the run stops\n",
                           s.step, s.t_star);
                return false;
            }
            if (const long lost = capsule->spread_contributions_lost(); lost > 0) {
                fmt::print(log,
                           "error: numerical blow-up by step {} (t* = {:.6g}): membrane nodes "
                           "moved more than a lattice cell in one step ({} force contributions "
                           "fell outside the slices being spread into); the run stops\n",
                           s.step, s.t_star, lost);
                return false;
            }
            if (const long outside = capsule->nodes_outside(); outside > 0) {
                fmt::print(log,
                           "error: at step {} (t* = {:.6g}) {} membrane nodes lie outside the "
                           "channel: the capsule reached the wall, which the lattice does not "
                           "resolve here (raise channel.cells_per_a0 or start the capsule "
                           "further from the wall); the run stops\n",
                           s.step, s.t_star, outside);
                return false;
            }
        }
        samples.push_back(s);
        sample_times.push_back(s.t_star);
        timeseries << fmt::format("{},{},{},{},{},{},{},{}", s.step, csv_number(s.t_star),
                                  csv_number(s.dpdz_star), csv_number(s.flow_rate),
                                  csv_number(s.flow_rate_exact), csv_number(s.centreline_velocity),
                                  csv_number(s.centreline_velocity_exact), csv_number(s.l2_error));
        if (capsule) {
            const CapsuleSample c = capsule->sample();
            capsule_samples.push_back(c);
            timeseries << fmt::format(
                ",{},{},{},{},{},{},{},{},{},{}", csv_number(c.r_over_R), csv_number(c.x_over_R),
                csv_number(c.y_over_R), csv_number(c.z_over_D), csv_number(c.d12),
                csv_number(c.d_shear_plane), csv_number(c.t_iso_mean), csv_number(c.t_iso_max),
                csv_number(c.volume_error), csv_number(c.area_error));
        }
        timeseries << "\n";
        return true;
    };
    const auto write_profile = [&] {
        const FlowProfile p = sim.profile();
        for (std::size_t b = 0; b < p.coordinate.size(); ++b)
            profiles << fmt::format("{},{},{},{}\n", csv_number(p.t_star),
                                    csv_number(p.coordinate[b]), csv_number(p.velocity[b]),
                                    csv_number(p.exact[b]));
    };

    const long checkpoint_interval =
        scene.run.checkpoint_every > 0.0
            ? std::max(1L, std::lround(scene.run.checkpoint_every * u.steps_per_t_star))
            : 0;
    const auto checkpoint = [&] {
#if defined(CAPFLOW_USE_HDF5)
        const std::string path =
            fmt::format("{}/checkpoint_{:010d}.h5", checkpoint_dir, sim.step());
        save_checkpoint(simulation, scene, path);
        if (root)
            io::prune_checkpoints(checkpoint_dir, scene.run.checkpoint_keep);
        fmt::print(log, "checkpoint {} (step {}, t* = {:.6g})\n", path, sim.step(), sim.t_star());
#endif
    };
    const auto healthy = [&] {
        const FlowSample f = sim.sample();
        if (!std::isfinite(f.max_velocity) || f.max_velocity > 0.5)
            return false;
        return !capsule ||
               (std::isfinite(capsule->largest_value()) && capsule->nodes_outside() == 0 &&
                capsule->spread_contributions_lost() == 0);
    };
    const auto dump_blow_up = [&] {
#if defined(CAPFLOW_USE_HDF5)
        // The state that blew up, for inspection; marked as not restartable. The last
        // good checkpoints stay in the checkpoint folder.
        save_checkpoint(simulation, scene, out_dir + "/blowup.h5", false);
        fmt::print(log, "diagnostic dump (not restartable): {}/blowup.h5\n", out_dir);
#endif
    };
    const long snapshot_interval =
        scene.run.snapshot_every > 0.0
            ? std::max(1L, std::lround(scene.run.snapshot_every * u.steps_per_t_star))
            : 0;
    std::vector<long> snapshot_steps;
    std::vector<double> snapshot_times;
    const std::string snapshot_dir = out_dir + "/snapshots";
    const auto snapshot = [&] {
#if defined(CAPFLOW_USE_HDF5)
        if (root) {
            std::error_code ignored;
            std::filesystem::create_directories(snapshot_dir, ignored);
        }
        save_snapshot(simulation, scene, snapshot_dir, snapshot_steps, snapshot_times);
#endif
    };
#if !defined(CAPFLOW_USE_HDF5)
    if (snapshot_interval > 0)
        throw InputError("run.snapshot_every", "snapshots need a build with HDF5");
#endif
    stop_requested = 0;
    std::signal(SIGTERM, request_stop);
    std::signal(SIGINT, request_stop);
    std::signal(SIGUSR1, request_stop);

    if (first_step == 0) {
        if (!write_sample()) {
            dump_blow_up();
            return exit_blow_up;
        }
        write_profile();
        if (snapshot_interval > 0)
            snapshot();
    } else {
        // The rows from the checkpoint's step on were dropped above (a run stopped between
        // its checkpoint and that step's sample has none): the restored state gives them
        // again, as the run that never stopped wrote them.
        const bool last = first_step == u.n_steps;
        if ((first_step % u.sample_interval == 0 || last) && !write_sample()) {
            dump_blow_up();
            return exit_blow_up;
        }
        if (first_step % u.profile_interval == 0 || last)
            write_profile();
    }
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    auto last_progress = start;
    double stepping_seconds = 0.0;
    bool blew_up = false, stopped = false;
    while (sim.step() < u.n_steps && !stopped) {
        // A chunk ends at the next sample or profile step: profile_every need not be a
        // multiple of sample_every.
        const long next_sample = (sim.step() / u.sample_interval + 1) * u.sample_interval;
        const long next_profile = (sim.step() / u.profile_interval + 1) * u.profile_interval;
        const long chunk_end = std::min({u.n_steps, next_sample, next_profile});
        const auto chunk_start = clock::now();
        bool capsule_left = false;
        while (sim.step() < chunk_end && !capsule_left && !stopped) {
            simulation.advance();
            // A membrane node that crosses the wall is caught within capsule_check_interval
            // steps, before its force, spread into solid cells, can corrupt the flow.
            if (sim.step() % capsule_check_interval == 0) {
                if (capsule)
                    capsule_left =
                        capsule->nodes_outside() > 0 || capsule->spread_contributions_lost() > 0;
                stopped = sim.communicator().max(static_cast<double>(stop_requested)) > 0.0;
            }
            if (checkpoint_interval > 0 && sim.step() % checkpoint_interval == 0 &&
                sim.step() < u.n_steps) {
                // Only a healthy state becomes a checkpoint; otherwise the sample below
                // reports the blow-up and the previous checkpoints stay the good ones.
                if (healthy())
                    checkpoint();
                else
                    capsule_left = true;
            }
            if (snapshot_interval > 0 && sim.step() % snapshot_interval == 0)
                snapshot();
        }
        memory::synchronize();
        stepping_seconds += std::chrono::duration<double>(clock::now() - chunk_start).count();
        // Off the sample grid only to report why the run stops there.
        const bool sample_now = sim.step() % u.sample_interval == 0 || sim.step() == u.n_steps ||
                                stopped || capsule_left;
        if (sample_now && !write_sample()) {
            blew_up = true;
            dump_blow_up();
            break;
        }
        if (stopped) {
            fmt::print(log, "stop signal: writing a checkpoint at step {}\n", sim.step());
            checkpoint();
            break;
        }
        if (sim.step() % u.profile_interval == 0 || sim.step() == u.n_steps)
            write_profile();
        const auto now = clock::now();
        if (std::chrono::duration<double>(now - last_progress).count() >=
            scene.run.progress_every) {
            const double mlups = 1e-6 * static_cast<double>(sim.n_fluid_cells()) *
                                 static_cast<double>(sim.step() - first_step) / stepping_seconds;
            const double elapsed = std::chrono::duration<double>(now - start).count();
            const double eta = elapsed / static_cast<double>(sim.step() - first_step) *
                               static_cast<double>(u.n_steps - sim.step());
            fmt::print(log, "step {:>9}/{}  t* = {:<10.5g} ", sim.step(), u.n_steps, sim.t_star());
            if (capsule)
                fmt::print(log, "r_c/R = {:<8.4f} D12 = {:<8.4f} ", capsule_samples.back().r_over_R,
                           capsule_samples.back().d12);
            fmt::print(log, "MLUPS = {:<9.1f} ETA {:.0f} s\n", mlups, eta);
            log.flush();
            last_progress = now;
        }
    }
    const double wall = std::chrono::duration<double>(clock::now() - start).count();
    // The end of a run is a checkpoint too: a longer t_star_end can continue from it.
    if (!blew_up && !stopped && checkpoint_interval > 0 && sim.step() > first_step)
        checkpoint();
    std::signal(SIGTERM, SIG_DFL);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGUSR1, SIG_DFL);
    const double mlups = stepping_seconds > 0.0
                             ? 1e-6 * static_cast<double>(sim.n_fluid_cells()) *
                                   static_cast<double>(sim.step() - first_step) / stepping_seconds
                             : 0.0;
    const PeriodComparison cmp = compare_last_period(samples, u);
    const DeviceInfo device = query_device();

#if defined(CAPFLOW_USE_HDF5)
    if (root) {
        timeseries.close();
        io::write_timeseries_h5(out_dir + "/timeseries.csv", out_dir + "/timeseries.h5");
    }
#endif
    std::ofstream summary;
    if (root)
        summary.open(out_dir + "/summary.json");
    summary << "{\n";
    summary << "  \"scene\": " << json_string(scene.name) << ",\n";
    summary << "  \"status\": "
            << json_string(blew_up   ? "blow-up"
                           : stopped ? "stopped by a signal"
                                     : "done")
            << ",\n";
    summary << "  \"first_step\": " << first_step << ",\n";
    summary << "  \"device\": " << json_string(device.backend + ": " + device.name) << ",\n";
    summary << "  \"precision\": " << json_string(io::to_string(scene.numerics.precision)) << ",\n";
    summary << "  \"population_format\": "
            << json_string(io::to_string(scene.numerics.population_format)) << ",\n";
    summary << "  \"lattice\": [" << sim.channel().nx << ", " << sim.channel().ny << ", "
            << sim.channel().nz << "],\n";
    summary << "  \"fluid_cells\": " << sim.n_fluid_cells() << ",\n";
    summary << "  \"ranks\": " << sim.slabs().n_ranks << ",\n";
    summary << "  \"derived\": {\"viscosity\": " << json_number(u.viscosity)
            << ", \"tau\": " << json_number(u.tau)
            << ", \"max_velocity\": " << json_number(u.max_velocity)
            << ", \"mach\": " << json_number(u.mach)
            << ", \"shear_rate\": " << json_number(u.shear_rate)
            << ", \"steps_per_t_star\": " << json_number(u.steps_per_t_star)
            << ", \"body_force0\": " << json_number(u.body_force0)
            << ", \"omega\": " << json_number(u.omega)
            << ", \"womersley\": " << json_number(u.womersley) << "},\n";
    summary << "  \"active_stages\": [";
    for (std::size_t i = 0; i < stages.size(); ++i)
        summary << (i ? ", " : "") << json_string(stages[i]);
    summary << "],\n";
    summary << "  \"cautions\": [";
    for (std::size_t i = 0; i < u.cautions.size(); ++i)
        summary << (i ? ", " : "") << json_string(u.cautions[i]);
    summary << "],\n";
    if (capsule)
        summary << "  \"capsule\": " << capsule_summary(scene, u, sample_times, capsule_samples)
                << ",\n";
    summary << "  \"steps\": " << sim.step() << ",\n";
    summary << "  \"t_star\": " << json_number(sim.t_star()) << ",\n";
    summary << "  \"wall_time_s\": " << json_number(wall) << ",\n";
    summary << "  \"mlups\": " << json_number(mlups) << ",\n";
    summary << "  \"last_period\": {\"l2_error_mean\": " << json_number(cmp.l2_error_mean)
            << ", \"l2_error_max\": " << json_number(cmp.l2_error_max)
            << ", \"flow_rate_phase_lag_deg\": " << json_number(cmp.phase_lag_deg)
            << ", \"flow_rate_amplitude_ratio\": " << json_number(cmp.amplitude_ratio) << "},\n";
    summary << "  \"scene_text\": " << json_string(scene.text) << "\n";
    summary << "}\n";

    fmt::print(log, "{} after {} steps, t* = {:.6g}: wall {:.2f} s, {:.1f} MLUPS",
               blew_up || stopped ? "stopped" : "done", sim.step(), sim.t_star(), wall, mlups);
    if (std::isfinite(cmp.l2_error_mean))
        fmt::print(log, ", L2 error {:.3e}", cmp.l2_error_mean);
    fmt::print(log, "\noutputs in {}\n", out_dir);
    return blew_up ? exit_blow_up : stopped ? exit_signal : exit_done;
}

} // namespace

int run_scene(const io::Scene& scene, const std::string& out_dir, const std::string& restart,
              std::ostream& log)
{
    if (scene.numerics.precision == io::Precision::fp32)
        return run_with<float>(scene, out_dir, restart, log);
    return run_with<double>(scene, out_dir, restart, log);
}

int verify_checkpoint(const std::string& path, [[maybe_unused]] std::ostream& out)
{
#if defined(CAPFLOW_USE_HDF5)
    const parallel::Communicator self = parallel::Communicator::self();
    const io::CheckpointHeader h = io::read_checkpoint_header(path, self);
    io::MembraneState membrane;
    if (h.precision == "fp32") {
        io::FluidSlab<float> slab{0, h.nz, {}};
        io::read_checkpoint(path, slab, membrane, self);
    } else {
        io::FluidSlab<double> slab{0, h.nz, {}};
        io::read_checkpoint(path, slab, membrane, self);
    }
    fmt::print(out,
               "{}: valid {}checkpoint, step {}, t* = {:.6g}, lattice {} x {} x {}, {}, "
               "{} membrane nodes, written by capflow {}\n",
               path, h.restartable ? "" : "(NOT restartable: blow-up dump) ", h.step, h.t_star,
               h.nx, h.ny, h.nz, h.precision, membrane.positions.size() / 3, h.version);
    return h.restartable ? exit_done : exit_bad_input;
#else
    throw InputError(path, "this build has no HDF5");
#endif
}

int check_scene(const io::Scene& scene, std::ostream& out)
{
    // Builds the simulation (geometry, wall links, lattice) without stepping it, so that
    // every error a run would meet at setup shows here.
    if (scene.numerics.precision == io::Precision::fp32) {
        const Simulation<float> sim(scene);
        print_parameters(scene, sim.fluid().units(), sim.fluid().channel(), out);
        print_stages(sim.stages(), out);
    } else {
        const Simulation<double> sim(scene);
        print_parameters(scene, sim.fluid().units(), sim.fluid().channel(), out);
        print_stages(sim.stages(), out);
    }
    return exit_done;
}

} // namespace capflow::app
