#pragma once
/// Atomic addition on backend memory from inside a for_each body.

#include "capflow/core/config.hpp"

#if !defined(__CUDA_ARCH__)
#include <atomic>
#endif

namespace capflow {

template <class T>
CAPFLOW_HD inline void atomic_add(T* address, T value)
{
#if defined(__CUDA_ARCH__)
    atomicAdd(address, value);
#else
    std::atomic_ref<T>(*address).fetch_add(value, std::memory_order_relaxed);
#endif
}

} // namespace capflow
