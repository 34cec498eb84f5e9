#include "capflow/core/stream.hpp"

#include "capflow/core/error.hpp"

#include <array>

namespace capflow {

namespace {

/// The stream StreamScope made current (nullptr: the default stream). Streams are used
/// from the one host thread that drives the simulation.
const Stream* current = nullptr;
/// Which scratch slots the living streams hold (slot 0 is the default stream's).
std::array<bool, detail::max_stream_slots> slot_taken{true};

} // namespace

Stream::Stream(bool high_priority)
{
    int slot = 1;
    while (slot < detail::max_stream_slots && slot_taken[static_cast<std::size_t>(slot)])
        ++slot;
    if (slot == detail::max_stream_slots)
        throw Error("more than " + std::to_string(detail::max_stream_slots - 1) +
                    " device streams at once");
#if defined(CAPFLOW_USE_CUDA)
    // Lower numbers are higher priorities; the range is the device's.
    int lowest = 0, highest = 0;
    CAPFLOW_CUDA_CHECK(cudaDeviceGetStreamPriorityRange(&lowest, &highest));
    // Non-blocking: not implicitly ordered against the default stream, so the two overlap.
    CAPFLOW_CUDA_CHECK(cudaStreamCreateWithPriority(&m_handle, cudaStreamNonBlocking,
                                                    high_priority ? highest : lowest));
#else
    (void)high_priority;
#endif
    // Taken only once the stream exists: a failed creation holds no slot.
    slot_taken[static_cast<std::size_t>(slot)] = true;
    m_slot = slot;
}

Stream::~Stream()
{
#if defined(CAPFLOW_USE_CUDA)
    cudaStreamSynchronize(m_handle);
    cudaStreamDestroy(m_handle);
#endif
    slot_taken[static_cast<std::size_t>(m_slot)] = false;
}

StreamScope::StreamScope(const Stream& stream) : m_previous(current)
{
    current = &stream;
}

StreamScope::~StreamScope()
{
    current = m_previous;
}

StreamEvent::StreamEvent()
{
#if defined(CAPFLOW_USE_CUDA)
    CAPFLOW_CUDA_CHECK(cudaEventCreateWithFlags(&m_event, cudaEventDisableTiming));
#endif
}

StreamEvent::~StreamEvent()
{
#if defined(CAPFLOW_USE_CUDA)
    cudaEventDestroy(m_event);
#endif
}

void StreamEvent::record()
{
#if defined(CAPFLOW_USE_CUDA)
    CAPFLOW_CUDA_CHECK(cudaEventRecord(m_event, detail::current_stream()));
#endif
}

void StreamEvent::wait() const
{
#if defined(CAPFLOW_USE_CUDA)
    CAPFLOW_CUDA_CHECK(cudaStreamWaitEvent(detail::current_stream(), m_event, 0));
#endif
}

namespace detail {

int current_stream_slot()
{
    return current ? current->slot() : 0;
}

#if defined(CAPFLOW_USE_CUDA)
cudaStream_t current_stream()
{
    return current ? current->handle() : cudaStream_t{};
}
#endif

} // namespace detail

} // namespace capflow
