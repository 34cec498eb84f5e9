#pragma once
/// Raw memory of the backend: device memory (cudaMalloc) with the CUDA backend,
/// 64-byte aligned host memory otherwise. DeviceBuffer is the owning interface.

#include <cstddef>

namespace capflow::memory {

void* allocate(std::size_t bytes);
void release(void* pointer) noexcept;
void copy_to_device(void* device, const void* host, std::size_t bytes);
void copy_to_host(void* host, const void* device, std::size_t bytes);
void copy_on_device(void* destination, const void* source, std::size_t bytes);
/// Waits until every kernel launched so far has finished (no-op on the CPU backend).
void synchronize();

} // namespace capflow::memory
