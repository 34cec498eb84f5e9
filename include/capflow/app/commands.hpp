#pragma once
/// The capflow commands: run, check, info, bench. Each returns the process exit code
/// (DESIGN.md: 0 done, 2 bad input, 3 blow-up, 4 stopped by a signal).

#include "capflow/io/scene.hpp"

#include <ostream>
#include <string>

namespace capflow::app {

inline constexpr int exit_done = 0;
inline constexpr int exit_bad_input = 2;
inline constexpr int exit_blow_up = 3;
inline constexpr int exit_signal = 4;     ///< stopped by a signal after writing a checkpoint
inline constexpr int exit_regression = 5; ///< bench --check: slower than the baseline

/// Runs the scene and writes timeseries.csv, profiles.csv and summary.json into out_dir.
/// restart: a checkpoint file, "latest" (the newest in DIR/checkpoints), or empty.
int run_scene(const io::Scene& scene, const std::string& out_dir, const std::string& restart,
              std::ostream& log);
/// Checks a checkpoint file (header, checksums); prints what it holds.
int verify_checkpoint(const std::string& path, std::ostream& out);

/// Prints the derived lattice parameters and the active stages without running.
int check_scene(const io::Scene& scene, std::ostream& out);

/// Prints the build and the device.
int print_info(std::ostream& out);

struct BenchOptions {
    std::string shape = "tube";
    int diameter = 80; ///< cells across (tube, duct) or between the plates
    int length = 320;  ///< cells along z
    std::string precision = "both";
    std::string collision = "trt";
    std::string wall = "bouzidi";
    std::string kernel = "specialised"; ///< specialised | generic | both
    /// Cells stored and threads launched: box | tiles16 | tiles8 | fluid | sparse | both | all;
    /// empty: box, or with a scene its numerics.storage.
    std::string cells;
    std::string wall_stage = "fused"; ///< wall rules: fused | separate (a pass) | both
    int steps = 100;                  ///< steps per timed repeat
    int repeats = 7;
    int warmup = 20;
    /// Bytes/s read + write of a device-to-device copy, the roofline's limit; 0: measured on
    /// the device at hand before the timings (measured_copy_bandwidth).
    double peak_bandwidth = 0.0;
    std::string json;  ///< write results as JSON lines here too
    std::string scene; ///< time the stages of this scene's full step instead (capsule cost)
    std::string check; ///< compare with this baseline (JSON lines of an earlier --json)
    /// Allowed loss against the baseline: medians of repeats on one card spread by ~1-2 %,
    /// so 5 % is a change in the code or the card, not noise.
    double check_tolerance = 0.05;
};

/// Times the fused kernel after warm-up; prints MLUPS, bytes per update, bandwidth ratio.
/// With options.check, returns exit_regression if a result is worse than its baseline.
int bench(const BenchOptions& options, std::ostream& out);

} // namespace capflow::app
