#include "capflow/core/stopwatch.hpp"

#include "capflow/core/error.hpp"

#include <chrono>

#if defined(CAPFLOW_USE_CUDA)
#include <cuda_runtime.h>
#endif

namespace capflow {

struct Stopwatch::Impl {
#if defined(CAPFLOW_USE_CUDA)
    cudaEvent_t begin{};
    cudaEvent_t end{};
#else
    std::chrono::steady_clock::time_point begin{};
#endif
};

Stopwatch::Stopwatch() : m_impl(std::make_unique<Impl>())
{
#if defined(CAPFLOW_USE_CUDA)
    CAPFLOW_CUDA_CHECK(cudaEventCreate(&m_impl->begin));
    CAPFLOW_CUDA_CHECK(cudaEventCreate(&m_impl->end));
#endif
}

Stopwatch::~Stopwatch()
{
#if defined(CAPFLOW_USE_CUDA)
    cudaEventDestroy(m_impl->begin);
    cudaEventDestroy(m_impl->end);
#endif
}

void Stopwatch::start()
{
#if defined(CAPFLOW_USE_CUDA)
    CAPFLOW_CUDA_CHECK(cudaEventRecord(m_impl->begin));
#else
    m_impl->begin = std::chrono::steady_clock::now();
#endif
}

double Stopwatch::stop()
{
#if defined(CAPFLOW_USE_CUDA)
    CAPFLOW_CUDA_CHECK(cudaEventRecord(m_impl->end));
    CAPFLOW_CUDA_CHECK(cudaEventSynchronize(m_impl->end));
    float milliseconds = 0.0f;
    CAPFLOW_CUDA_CHECK(cudaEventElapsedTime(&milliseconds, m_impl->begin, m_impl->end));
    return 1e-3 * static_cast<double>(milliseconds);
#else
    const auto end = std::chrono::steady_clock::now();
    return std::chrono::duration<double>(end - m_impl->begin).count();
#endif
}

} // namespace capflow
