#pragma once
/// Checkpoints of a Simulation: what it writes (io/checkpoint.hpp) and how a restart
/// checks that the checkpoint belongs to the scene.

#include "capflow/app/simulation.hpp"

#include <string>

namespace capflow::app {

/// The physics a restart must match, one "key = value" line each: lattice, precision,
/// collision, wall rule, tau, drive, capsule parameters. Run keys (length, intervals)
/// may change between a checkpoint and its restart.
std::string physics_fingerprint(const io::Scene& scene, const io::LatticeUnits& units,
                                const geometry::Channel& channel);

/// Writes the simulation's state to `path` (collective over the ranks).
template <class Real>
void save_checkpoint(Simulation<Real>& sim, const io::Scene& scene, const std::string& path,
                     bool restartable = true);

/// Restores the state of `path`; throws an InputError that lists every physics key
/// that differs from the scene, or an Error for a missing, truncated or corrupted file.
template <class Real>
void restore_checkpoint(Simulation<Real>& sim, const io::Scene& scene, const std::string& path);

/// Writes a snapshot (io/snapshot.hpp) of the fluid, decimated by scene.run.snapshot_stride,
/// and of the membrane into `folder`; steps and times list the series (this one is added).
template <class Real>
void save_snapshot(Simulation<Real>& sim, const io::Scene& scene, const std::string& folder,
                   std::vector<long>& steps, std::vector<double>& times);

} // namespace capflow::app
