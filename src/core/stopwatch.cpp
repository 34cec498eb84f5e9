#include "capflow/core/stopwatch.hpp"

#include "capflow/core/error.hpp"
#include "capflow/core/stream.hpp"

#include <algorithm>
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

struct StageClock::Impl {
    std::vector<std::string> names;         ///< every stage, in the order first marked
    std::vector<std::vector<double>> times; ///< per stage, one entry per finished step
    /// Per step not yet finished, its stages by index into names, and its marks: [0] at
    /// begin(), [k] after stage k - 1. Kept until finish(), so the host queues steps
    /// ahead of the device as it does untimed.
    struct Step {
        std::vector<std::size_t> stages;
#if defined(CAPFLOW_USE_CUDA)
        std::vector<cudaEvent_t> marks;
#else
        std::vector<std::chrono::steady_clock::time_point> marks;
#endif
    };
    std::vector<Step> pending;
    std::size_t n_pending = 0; ///< steps of pending in use (their events are reused)
};

StageClock::StageClock() : m_impl(std::make_unique<Impl>()) {}

StageClock::~StageClock()
{
#if defined(CAPFLOW_USE_CUDA)
    for (Impl::Step& step : m_impl->pending)
        for (cudaEvent_t e : step.marks)
            cudaEventDestroy(e);
#endif
}

namespace {

#if defined(CAPFLOW_USE_CUDA)
void record_mark(std::vector<cudaEvent_t>& marks, std::size_t k)
{
    if (k == marks.size()) {
        marks.emplace_back();
        CAPFLOW_CUDA_CHECK(cudaEventCreate(&marks.back()));
    }
    CAPFLOW_CUDA_CHECK(cudaEventRecord(marks[k], detail::current_stream()));
}
#else
void record_mark(std::vector<std::chrono::steady_clock::time_point>& marks, std::size_t k)
{
    if (k == marks.size())
        marks.emplace_back();
    marks[k] = std::chrono::steady_clock::now();
}
#endif

} // namespace

void StageClock::begin()
{
    Impl& m = *m_impl;
    if (m.n_pending == m.pending.size())
        m.pending.emplace_back();
    Impl::Step& step = m.pending[m.n_pending++];
    step.stages.clear();
    record_mark(step.marks, 0);
}

void StageClock::mark(const char* stage)
{
    Impl& m = *m_impl;
    const auto found = std::find(m.names.begin(), m.names.end(), stage);
    const std::size_t index = static_cast<std::size_t>(found - m.names.begin());
    if (found == m.names.end()) {
        m.names.emplace_back(stage);
        m.times.emplace_back();
    }
    Impl::Step& step = m.pending[m.n_pending - 1];
    step.stages.push_back(index);
    record_mark(step.marks, step.stages.size());
}

void StageClock::finish()
{
    Impl& m = *m_impl;
    for (std::size_t s = 0; s < m.n_pending; ++s) {
        const Impl::Step& step = m.pending[s];
        for (std::size_t k = 0; k < step.stages.size(); ++k) {
#if defined(CAPFLOW_USE_CUDA)
            CAPFLOW_CUDA_CHECK(cudaEventSynchronize(step.marks[k + 1]));
            float milliseconds = 0.0f;
            CAPFLOW_CUDA_CHECK(
                cudaEventElapsedTime(&milliseconds, step.marks[k], step.marks[k + 1]));
            const double seconds = 1e-3 * static_cast<double>(milliseconds);
#else
            const double seconds =
                std::chrono::duration<double>(step.marks[k + 1] - step.marks[k]).count();
#endif
            m.times[step.stages[k]].push_back(seconds);
        }
    }
    m.n_pending = 0;
}

std::vector<std::pair<std::string, double>> StageClock::medians() const
{
    std::vector<std::pair<std::string, double>> out;
    for (std::size_t i = 0; i < m_impl->names.size(); ++i) {
        std::vector<double> t = m_impl->times[i];
        std::sort(t.begin(), t.end());
        out.emplace_back(m_impl->names[i], t.empty() ? 0.0 : t[t.size() / 2]);
    }
    return out;
}

} // namespace capflow
