#include "capflow/core/residency_cap.hpp"

#include "capflow/core/error.hpp"

#include <algorithm>

#if defined(CAPFLOW_USE_CUDA)
#include <cuda_runtime.h>
#endif

namespace capflow {

namespace {

/// The bytes for_each's launches ask for; set by the ResidencyCap alive (one host thread
/// drives the device).
std::size_t cap_bytes = 0;

} // namespace

namespace detail {

std::size_t residency_cap_bytes()
{
    return cap_bytes;
}

std::size_t residency_cap_bytes_for(int blocks, std::size_t shared_per_multiprocessor,
                                    std::size_t reserved_per_block, std::size_t kept_free)
{
    if (blocks <= 0 || shared_per_multiprocessor <= kept_free)
        return 0;
    const auto k = static_cast<std::size_t>(blocks);
    std::size_t per_block = (shared_per_multiprocessor - kept_free) / k;
    // Where the bytes kept free would hold one block more, keep fewer: that block must
    // not fit.
    per_block = std::max(per_block, shared_per_multiprocessor / (k + 1) + 1);
    return per_block > reserved_per_block ? per_block - reserved_per_block : 0;
}

} // namespace detail

ResidencyCap::ResidencyCap(int blocks) : m_previous(cap_bytes)
{
    if (blocks <= 0)
        return;
#if defined(CAPFLOW_USE_CUDA)
    int device = 0, per_multiprocessor = 0, reserved = 0;
    CAPFLOW_CUDA_CHECK(cudaGetDevice(&device));
    CAPFLOW_CUDA_CHECK(cudaDeviceGetAttribute(&per_multiprocessor,
                                              cudaDevAttrMaxSharedMemoryPerMultiprocessor, device));
    CAPFLOW_CUDA_CHECK(
        cudaDeviceGetAttribute(&reserved, cudaDevAttrReservedSharedMemoryPerBlock, device));
    // An eighth of the multiprocessor's shared memory stays free: the chain's block sums
    // take up to 15 KB a block.
    const auto total = static_cast<std::size_t>(per_multiprocessor);
    cap_bytes = detail::residency_cap_bytes_for(blocks, total, static_cast<std::size_t>(reserved),
                                                total / 8);
#endif
}

ResidencyCap::~ResidencyCap()
{
    cap_bytes = m_previous;
}

} // namespace capflow
