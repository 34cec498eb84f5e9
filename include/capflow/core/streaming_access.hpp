#pragma once
/// Stores of data written once per pass and not read again within it (the lattice
/// populations a step writes), marked so that the GPU's L2 evicts their lines first.
///
/// The fused step streams the populations through L2 at the copy rate: on an H100 it
/// replaces the 50 MB cache about every 17 us. What a step writes is read only in the
/// next step, long after it left the cache; stored with the streaming hint (PTX
/// st.global.cs: evict-first), it takes its victims among its own lines instead of among
/// the lines the step's pulls still share (neighbouring warps read the two ends of one
/// sector) and the capsule's chain beside it keeps. Measured on an H200 (docs/
/// performance.md, twenty-eighth session): +2.6 % (fp32) and +11 % (fp16s) on the paper's
/// lattice. The same hint on the loads lost (-24 % alone, -3 % with it on the stores).
/// On the CPU these are plain stores.

#include "capflow/core/config.hpp"

#include <cstdint>

namespace capflow {

CAPFLOW_HD inline void store_streaming(float* p, float v)
{
#if defined(__CUDA_ARCH__)
    __stcs(p, v);
#else
    *p = v;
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

CAPFLOW_HD inline void store_streaming(std::uint16_t* p, std::uint16_t v)
{
#if defined(__CUDA_ARCH__)
    __stcs(p, v);
#else
    *p = v;
#endif
}

} // namespace capflow
