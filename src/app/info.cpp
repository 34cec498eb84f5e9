#include "capflow/app/commands.hpp"
#include "capflow/core/device_info.hpp"
#include "capflow/parallel/communicator.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#ifndef CAPFLOW_VERSION
#define CAPFLOW_VERSION "unknown"
#endif
#ifndef CAPFLOW_GIT_COMMIT
#define CAPFLOW_GIT_COMMIT "unknown"
#endif

namespace capflow::app {

int print_info(std::ostream& out)
{
    fmt::print(out, "capflow {} (commit {})\n", CAPFLOW_VERSION, CAPFLOW_GIT_COMMIT);
    fmt::print(out, "backend   {}\n", gpu_backend ? "cuda" : "openmp");
#if defined(CAPFLOW_USE_MPI)
    fmt::print(out, "mpi       on (halo faces {})\n",
               parallel::Communicator::accepts_backend_memory()
                   ? "sent from backend memory in place"
                   : "staged through the host: MPI is not CUDA-aware");
#else
    fmt::print(out, "mpi       off\n");
#endif
#if defined(CAPFLOW_USE_HDF5)
    fmt::print(out, "hdf5      on\n");
#else
    fmt::print(out, "hdf5      off\n");
#endif
    const DeviceInfo device = query_device();
    fmt::print(out, "device    {}\n", device.name);
    if (device.backend == "cuda")
        fmt::print(out, "          compute capability {}.{}, {} SMs, {:.1f} GiB\n",
                   device.compute_capability / 10, device.compute_capability % 10,
                   device.multiprocessors, device.memory_gib);
    else
        fmt::print(out, "          {} OpenMP threads\n", device.multiprocessors);
    return exit_done;
}

} // namespace capflow::app
