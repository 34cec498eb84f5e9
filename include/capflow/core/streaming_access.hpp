#pragma once
/// Loads and stores of data touched once per pass (the lattice populations), marked so
/// that the GPU's L2 evicts their lines first.
///
/// The fused step streams the populations through L2 at the copy rate: on an H100 it
/// replaces the 50 MB cache about every 17 us, faster than the capsule's chain of short
/// kernels beside it gets from one kernel to the next. Loaded and stored with the
/// streaming hint (PTX ld.global.cs / st.global.cs: evict-first in L1 and L2), the
/// populations take their victims among their own lines, so the chain's nodes, mesh and
/// velocity field, written by one kernel and read by the next, stay in L2. Every value is
/// read once a step (pull streaming), so the hint takes no reuse from the fluid.
/// On the CPU these are plain accesses.

#include "capflow/core/config.hpp"

#include <cstdint>

namespace capflow {

CAPFLOW_HD inline float load_streaming(const float* p)
{
#if defined(__CUDA_ARCH__)
    return __ldcs(p);
#else
    return *p;
#endif
}

CAPFLOW_HD inline void store_streaming(float* p, float v)
{
#if defined(__CUDA_ARCH__)
    __stcs(p, v);
#else
    *p = v;
#endif
}

CAPFLOW_HD inline double load_streaming(const double* p)
{
#if defined(__CUDA_ARCH__)
    return __ldcs(p);
#else
    return *p;
#endif
}

CAPFLOW_HD inline void store_streaming(double* p, double v)
{
#if defined(__CUDA_ARCH__)
    __stcs(p, v);
#else
    *p = v;
#endif
}

CAPFLOW_HD inline std::uint16_t load_streaming(const std::uint16_t* p)
{
#if defined(__CUDA_ARCH__)
    return __ldcs(p);
#else
    return *p;
#endif
}

CAPFLOW_HD inline void store_streaming(std::uint16_t* p, std::uint16_t v)
{
#if defined(__CUDA_ARCH__)
    __stcs(p, v);
#else
    *p = v;
#endif
}

} // namespace capflow
