#include "capflow/core/device_memory.hpp"

#include "capflow/core/error.hpp"
#include "capflow/core/stream.hpp"

#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

#if defined(CAPFLOW_USE_CUDA)
#include <cuda_runtime.h>
#endif

namespace capflow::memory {

#if defined(CAPFLOW_USE_CUDA)
namespace {

/// A copy ordered in the current stream, finished on return. On the default stream
/// cudaMemcpy does exactly that; a scoped stream is not ordered against the default one,
/// so its copies queue behind its own kernels and wait for that stream alone.
void copy_in_current_stream(void* destination, const void* source, std::size_t bytes,
                            cudaMemcpyKind kind)
{
    if (detail::current_stream_slot() == 0) {
        CAPFLOW_CUDA_CHECK(cudaMemcpy(destination, source, bytes, kind));
        return;
    }
    const cudaStream_t stream = detail::current_stream();
    CAPFLOW_CUDA_CHECK(cudaMemcpyAsync(destination, source, bytes, kind, stream));
    CAPFLOW_CUDA_CHECK(cudaStreamSynchronize(stream));
}

} // namespace
#endif

void* allocate(std::size_t bytes)
{
    if (bytes == 0)
        return nullptr;
#if defined(CAPFLOW_USE_CUDA)
    void* pointer = nullptr;
    CAPFLOW_CUDA_CHECK(cudaMalloc(&pointer, bytes));
    return pointer;
#else
    // 64-byte alignment: one cache line, the widest AVX-512 load.
    constexpr std::size_t alignment = 64;
    const std::size_t rounded = (bytes + alignment - 1) / alignment * alignment;
    void* pointer = std::aligned_alloc(alignment, rounded);
    if (pointer == nullptr)
        throw Error("cannot allocate " + std::to_string(bytes) + " bytes of host memory");
    return pointer;
#endif
}

void release(void* pointer) noexcept
{
    if (pointer == nullptr)
        return;
#if defined(CAPFLOW_USE_CUDA)
    cudaFree(pointer);
#else
    std::free(pointer);
#endif
}

void copy_to_device(void* device, const void* host, std::size_t bytes)
{
    if (bytes == 0)
        return;
#if defined(CAPFLOW_USE_CUDA)
    copy_in_current_stream(device, host, bytes, cudaMemcpyHostToDevice);
#else
    std::memcpy(device, host, bytes);
#endif
}

void copy_to_host(void* host, const void* device, std::size_t bytes)
{
    if (bytes == 0)
        return;
#if defined(CAPFLOW_USE_CUDA)
    copy_in_current_stream(host, device, bytes, cudaMemcpyDeviceToHost);
#else
    std::memcpy(host, device, bytes);
#endif
}

void copy_on_device(void* destination, const void* source, std::size_t bytes)
{
    if (bytes == 0)
        return;
#if defined(CAPFLOW_USE_CUDA)
    copy_in_current_stream(destination, source, bytes, cudaMemcpyDeviceToDevice);
#else
    std::memcpy(destination, source, bytes);
#endif
}

void synchronize()
{
#if defined(CAPFLOW_USE_CUDA)
    CAPFLOW_CUDA_CHECK(cudaDeviceSynchronize());
#endif
}

} // namespace capflow::memory
