#include "capflow/core/error.hpp"

#include <string>

#if defined(CAPFLOW_USE_CUDA)
#include <cuda_runtime.h>
#endif

namespace capflow {

void throw_cuda_error(int code, const char* what, const char* file, int line)
{
    std::string message = std::string("CUDA error ") + std::to_string(code);
#if defined(CAPFLOW_USE_CUDA)
    message += " (" + std::string(cudaGetErrorString(static_cast<cudaError_t>(code))) + ")";
#endif
    message += " in " + std::string(what) + " at " + file + ":" + std::to_string(line);
    throw Error(message);
}

void check_last_launch([[maybe_unused]] const char* file, [[maybe_unused]] int line)
{
#if defined(CAPFLOW_USE_CUDA)
    const cudaError_t launch = cudaGetLastError();
    if (launch != cudaSuccess)
        throw_cuda_error(static_cast<int>(launch), "kernel launch", file, line);
#if !defined(NDEBUG)
    const cudaError_t run = cudaDeviceSynchronize();
    if (run != cudaSuccess)
        throw_cuda_error(static_cast<int>(run), "kernel execution", file, line);
#endif
#endif
}

} // namespace capflow
