#pragma once
/// What the build and the machine offer: backend, device name, memory, threads.

#include <string>

namespace capflow {

struct DeviceInfo {
    std::string backend;     ///< "cuda" or "openmp"
    std::string name;        ///< GPU name, or the CPU description
    double memory_gib = 0.0; ///< device memory (GPU) or 0 where not queried
    int multiprocessors = 0; ///< SMs (GPU) or OpenMP threads (CPU)
    int compute_capability = 0;
};

/// Queries the device that this process uses; throws Error when a GPU build finds no GPU.
DeviceInfo query_device();

/// Selects the device for this process: node-local rank modulo device count (GPU builds).
void select_device(int node_local_rank);

} // namespace capflow
