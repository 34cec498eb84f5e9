#pragma once
/// Double-precision products and sums that the compiler may not contract into fused
/// multiply-adds. nvcc contracts a * b + c by default; the host build for x86-64 has no
/// FMA to contract into. Written with these, a sum on the GPU rounds as the CPU's does,
/// operation by operation: the same bits on every backend.

#include "capflow/core/config.hpp"

namespace capflow {

CAPFLOW_HD inline double unfused_mul(double a, double b)
{
#if defined(__CUDA_ARCH__)
    return __dmul_rn(a, b);
#else
    return a * b;
#endif
}

CAPFLOW_HD inline double unfused_add(double a, double b)
{
#if defined(__CUDA_ARCH__)
    return __dadd_rn(a, b);
#else
    return a + b;
#endif
}

} // namespace capflow
