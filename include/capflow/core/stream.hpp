#pragma once
/// Streams of device work. Everything capflow launches goes to the current stream: the
/// device's default stream, or the one a StreamScope names while it is alive. Two
/// streams let independent work overlap on the device (the capsule's coupling beside the
/// fluid slices it does not force); StreamEvent orders them where one needs the other.
/// On the CPU backend work runs at once, in the order it is called, and these are no-ops.

#if defined(CAPFLOW_USE_CUDA)
#include <cuda_runtime.h>
#endif

namespace capflow {

class Stream {
public:
    /// A high-priority stream's blocks take the multiprocessors that free up before the
    /// queued blocks of normal streams: a short kernel chain beside a long kernel then
    /// waits for a few blocks, not for the long kernel.
    explicit Stream(bool high_priority);
    ~Stream();
    Stream(const Stream&) = delete;
    Stream& operator=(const Stream&) = delete;

    /// Index of this stream's scratch memory (reductions), 1 and up; 0 is the default
    /// stream's.
    int slot() const { return m_slot; }
#if defined(CAPFLOW_USE_CUDA)
    cudaStream_t handle() const
    {
        return m_handle;
    }
#endif

private:
    int m_slot = 0;
#if defined(CAPFLOW_USE_CUDA)
    cudaStream_t m_handle{};
#endif
};

/// While alive, launches, reductions and copies go to `stream`; then back to the
/// stream that was current before. The stream's work is not ordered against the
/// default stream's: order it with StreamEvent.
class StreamScope {
public:
    explicit StreamScope(const Stream& stream);
    ~StreamScope();
    StreamScope(const StreamScope&) = delete;
    StreamScope& operator=(const StreamScope&) = delete;

private:
    const Stream* m_previous;
};

/// A point in a stream's work: record() marks the current stream's work queued so far,
/// wait() makes work queued later in the current stream start only after it.
class StreamEvent {
public:
    StreamEvent();
    ~StreamEvent();
    StreamEvent(const StreamEvent&) = delete;
    StreamEvent& operator=(const StreamEvent&) = delete;

    void record();
    void wait() const;

private:
#if defined(CAPFLOW_USE_CUDA)
    cudaEvent_t m_event{};
#endif
};

namespace detail {

inline constexpr int max_stream_slots = 8;
/// The current stream's slot (0: the default stream).
int current_stream_slot();
#if defined(CAPFLOW_USE_CUDA)
/// The current stream (0: the default stream).
cudaStream_t current_stream();
#endif

} // namespace detail

} // namespace capflow
