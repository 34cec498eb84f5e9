#include "capflow/core/device_info.hpp"

#include "capflow/core/error.hpp"

#include <fstream>
#include <string>

#if defined(CAPFLOW_USE_CUDA)
#include <cuda_runtime.h>
#else
#include <omp.h>
#endif

namespace capflow {

namespace {

#if !defined(CAPFLOW_USE_CUDA)
std::string cpu_model_name()
{
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string line;
    while (std::getline(cpuinfo, line))
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon != std::string::npos)
                return line.substr(colon + 2);
        }
    return "unknown CPU";
}
#endif

} // namespace

DeviceInfo query_device()
{
    DeviceInfo info;
#if defined(CAPFLOW_USE_CUDA)
    int device = 0;
    int n_devices = 0;
    const cudaError_t status = cudaGetDeviceCount(&n_devices);
    if (status != cudaSuccess || n_devices == 0)
        throw Error("this is a CUDA build of capflow but no CUDA device is visible (" +
                    std::string(cudaGetErrorString(status)) + ")");
    CAPFLOW_CUDA_CHECK(cudaGetDevice(&device));
    cudaDeviceProp properties{};
    CAPFLOW_CUDA_CHECK(cudaGetDeviceProperties(&properties, device));
    info.backend = "cuda";
    info.name = properties.name;
    info.memory_gib = static_cast<double>(properties.totalGlobalMem) / (1024.0 * 1024.0 * 1024.0);
    info.multiprocessors = properties.multiProcessorCount;
    info.compute_capability = 10 * properties.major + properties.minor;
#else
    info.backend = "openmp";
    info.name = cpu_model_name();
    info.multiprocessors = omp_get_max_threads();
#endif
    return info;
}

void select_device([[maybe_unused]] int node_local_rank)
{
#if defined(CAPFLOW_USE_CUDA)
    int n_devices = 0;
    if (cudaGetDeviceCount(&n_devices) != cudaSuccess || n_devices == 0)
        throw Error("this is a CUDA build of capflow but no CUDA device is visible");
    CAPFLOW_CUDA_CHECK(cudaSetDevice(node_local_rank % n_devices));
#endif
}

} // namespace capflow
