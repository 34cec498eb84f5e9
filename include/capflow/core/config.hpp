#pragma once
/// Build-wide definitions: the host/device function marker and the index type.
///
/// Physics written once is marked CAPFLOW_HD and compiled for the CPU by the
/// C++ compiler, or for both host and device by nvcc when the CUDA backend is on.

#include <cstdint>

#if defined(__CUDACC__)
#define CAPFLOW_HD __host__ __device__
#define CAPFLOW_DEVICE_COMPILER 1
#else
#define CAPFLOW_HD
#define CAPFLOW_DEVICE_COMPILER 0
#endif

// The marker of a lambda that for_each, reduce or segmented_reduce runs. With the CUDA
// backend those always launch kernels, so the lambda is device code only. A __host__
// __device__ lambda would be wrapped by nvcc in a type-erased holder whose copy calls a
// function pointer that is set per translation unit: a lambda in a template instantiated
// in two units (fill<float>) then jumped to a null pointer on its first copy, and every
// launch paid a heap allocation. A __device__ lambda is a plain struct of its captures.
#if defined(__CUDACC__) && defined(CAPFLOW_USE_CUDA)
#define CAPFLOW_LAMBDA __device__
#else
#define CAPFLOW_LAMBDA
#endif

// Full unrolling of the 19-velocity loops. The host pass of nvcc hands pragmas to
// g++, which rejects "unroll"; in a CUDA build the host copy is not the hot path.
#if defined(__CUDA_ARCH__)
#define CAPFLOW_UNROLL _Pragma("unroll")
#elif defined(__CUDACC__)
#define CAPFLOW_UNROLL
#elif defined(__GNUC__) && !defined(__clang__)
#define CAPFLOW_UNROLL _Pragma("GCC unroll 19")
#else
#define CAPFLOW_UNROLL
#endif

namespace capflow {

/// Signed index of cells, nodes and elements: 64 bits, so lattices beyond 2^31 cells work.
using Index = std::int64_t;

/// True when this build runs its kernels on a CUDA device.
inline constexpr bool gpu_backend =
#if defined(CAPFLOW_USE_CUDA)
    true;
#else
    false;
#endif

} // namespace capflow
