#pragma once
/// Loads and stores of the populations with a cache hint the launch chooses.
///
/// The fused step streams the populations through the GPU's L2 at the copy rate: on an
/// H100 it replaces the 50 MB cache about every 17 us, faster than the capsule's chain of
/// short kernels beside it gets from one kernel to the next. With the streaming hint
/// (PTX ld.global.cs / st.global.cs, evict-first in L1 and L2) the populations take their
/// victims among their own lines, and the chain's nodes, mesh and velocity field stay
/// in L2. Every population is read once a step (pull streaming), so the hint takes no
/// reuse from the fluid. Measured on an H200 (docs/performance.md, twenty-eighth and
/// thirtieth sessions), only the kernel that runs beside the chain takes it, and only with
/// 16-bit populations: there the Fig. 5 step is 2-3 % shorter and the kernel alone as
/// fast; with fp32 populations the step is no shorter and the kernel alone 15 % slower,
/// and in fp64 the step is 7 % longer. On the CPU both are plain accesses.

#include "capflow/core/config.hpp"
#include "capflow/lbm/kernels/population_format.hpp"

#include <cstdint>

namespace capflow::lbm {

enum class CacheHint {
    keep,       ///< plain loads and stores
    evict_first ///< the streaming hint: the lines are the first L1 and L2 give up
};

namespace detail {

template <class T>
CAPFLOW_HD inline T load_evict_first(const T* p)
{
#if defined(__CUDA_ARCH__)
    return __ldcs(p);
#else
    return *p;
#endif
}

template <class T>
CAPFLOW_HD inline void store_evict_first(T* p, T v)
{
#if defined(__CUDA_ARCH__)
    __stcs(p, v);
#else
    *p = v;
#endif
}

CAPFLOW_HD inline Fp16s load_evict_first(const Fp16s* p)
{
    return Fp16s{load_evict_first(&p->bits)};
}

CAPFLOW_HD inline void store_evict_first(Fp16s* p, Fp16s v)
{
    store_evict_first(&p->bits, v.bits);
}

} // namespace detail

template <CacheHint hint, class Stored>
CAPFLOW_HD inline Stored load_population(const Stored* p)
{
    if constexpr (hint == CacheHint::evict_first)
        return detail::load_evict_first(p);
    else
        return *p;
}

template <CacheHint hint, class Stored>
CAPFLOW_HD inline void store_population(Stored* p, Stored v)
{
    if constexpr (hint == CacheHint::evict_first)
        detail::store_evict_first(p, v);
    else
        *p = v;
}

} // namespace capflow::lbm
