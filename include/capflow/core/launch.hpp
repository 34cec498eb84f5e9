#pragma once
/// The launch layer: the only code that knows the backend.
///
/// for_each(n, f) calls f(i) for i in [0, n): one CUDA thread per index with the
/// CUDA backend, an OpenMP loop otherwise. reduce(n, identity, f) sums f(i) in a
/// fixed order for a given backend and size (not the thread count), so results repeat
/// bitwise from run to run. f is a functor or a CAPFLOW_LAMBDA lambda captured by value.
/// for_each<min_blocks, block_threads>(n, f) launches blocks of block_threads (256 unless
/// given) and asks the compiler to fit min_blocks of them on each multiprocessor
/// (registers capped to match): for a kernel whose speed is the loads it keeps in flight,
/// occupancy traded against registers (the fused fluid kernel).

#include "capflow/core/config.hpp"
#include "capflow/core/device_buffer.hpp"
#include "capflow/core/error.hpp"
#include "capflow/core/stream.hpp"

#include <algorithm>
#include <vector>

#if defined(CAPFLOW_USE_CUDA) && !defined(__CUDACC__)
// With the CUDA backend, a source that launches kernels must be compiled by nvcc:
// list it in its target's device sources (capflow_device_sources).
#error "capflow/core/launch.hpp needs nvcc in a CUDA build"
#endif

namespace capflow {

/// Lanes of a group in for_each_group_sum: a warp on the GPU.
inline constexpr int group_lanes = 32;

#if defined(CAPFLOW_USE_CUDA)

namespace detail {

inline constexpr int block_size = 256;
inline constexpr Index max_reduce_blocks = 1024;

template <int min_blocks, int block_threads, class F>
__global__ void __launch_bounds__(block_threads, min_blocks) for_each_kernel(Index n, F f)
{
    const Index i = static_cast<Index>(blockIdx.x) * block_threads + threadIdx.x;
    if (i < n)
        f(i);
}

/// Sum of every thread's value over the block, in a fixed tree order (deterministic);
/// the result is valid in thread 0.
template <class T>
__device__ T block_sum(T sum)
{
    // Raw storage: __shared__ variables cannot have constructors (T may have them).
    __shared__ alignas(T) unsigned char storage[block_size * sizeof(T)];
    T* shared = reinterpret_cast<T*>(storage);
    shared[threadIdx.x] = sum;
    __syncthreads();
    for (int stride = block_size / 2; stride > 0; stride /= 2) {
        if (static_cast<int>(threadIdx.x) < stride)
            shared[threadIdx.x] = shared[threadIdx.x] + shared[threadIdx.x + stride];
        __syncthreads();
    }
    return shared[0];
}

template <class T, class F>
__global__ void __launch_bounds__(block_size) reduce_kernel(Index n, T identity, F f, T* partial)
{
    T sum = identity;
    for (Index i = static_cast<Index>(blockIdx.x) * block_size + threadIdx.x; i < n;
         i += static_cast<Index>(gridDim.x) * block_size)
        sum = sum + f(i);
    sum = block_sum(sum);
    if (threadIdx.x == 0)
        partial[blockIdx.x] = sum;
}

template <class T, class F>
__global__ void __launch_bounds__(block_size)
    segmented_reduce_kernel(Index segment_length, T identity, F f, T* out)
{
    const Index segment = blockIdx.x;
    T sum = identity;
    for (Index i = threadIdx.x; i < segment_length; i += block_size)
        sum = sum + f(segment, i);
    sum = block_sum(sum);
    if (threadIdx.x == 0)
        out[segment] = sum;
}

/// T read from global memory at the L2 cache, past this multiprocessor's L1: partial sums
/// that other blocks of the same kernel wrote.
template <class T>
__device__ T load_from_l2(const T* p)
{
    static_assert(sizeof(T) % sizeof(unsigned) == 0, "load_from_l2 moves 32-bit words");
    constexpr int n_words = static_cast<int>(sizeof(T) / sizeof(unsigned));
    const auto* words = reinterpret_cast<const unsigned*>(p);
    unsigned loaded[n_words];
    for (int w = 0; w < n_words; ++w)
        loaded[w] = __ldcg(words + w);
    T v;
    __builtin_memcpy(&v, loaded, sizeof(T));
    return v;
}

/// reduce_kernel and sum_partials_kernel in one launch: each block writes its partial sum,
/// and the block that finishes last (counted in *finished) adds the partials in
/// sum_partials_kernel's order, so the result is theirs bitwise. It writes *result, and
/// *mirror where given (mapped host memory: the host reads it after the kernel, with no
/// copy queued behind it), and leaves *finished at zero for the next reduction in the
/// stream. One kernel fewer in a chain of dependent small ones.
template <class T, class F>
__global__ void __launch_bounds__(block_size)
    reduce_once_kernel(Index n, T identity, F f, T* partial, unsigned* finished, T* result,
                       T* mirror)
{
    T sum = identity;
    for (Index i = static_cast<Index>(blockIdx.x) * block_size + threadIdx.x; i < n;
         i += static_cast<Index>(gridDim.x) * block_size)
        sum = sum + f(i);
    sum = block_sum(sum);
    __shared__ bool last;
    if (threadIdx.x == 0) {
        partial[blockIdx.x] = sum;
        // The partial reaches the L2 before the count says so.
        __threadfence();
        last = atomicAdd(finished, 1u) == gridDim.x - 1;
    }
    __syncthreads();
    if (!last)
        return;
    __threadfence();
    T total = identity;
    for (Index i = threadIdx.x; i < static_cast<Index>(gridDim.x); i += block_size)
        total = total + load_from_l2(partial + i);
    total = block_sum(total);
    if (threadIdx.x == 0) {
        *result = total;
        if (mirror)
            *mirror = total;
        *finished = 0;
    }
}

/// Device memory for the partial sums of reductions, grown on demand and kept: a
/// reduction then costs no allocation (cudaMalloc and cudaFree synchronise the device,
/// tens of microseconds each, more than a capsule-sized reduction itself). One buffer
/// per stream: reductions in two streams may run at the same time.
template <class T>
T* reduction_scratch(Index n)
{
    static DeviceBuffer<T> buffers[max_stream_slots];
    DeviceBuffer<T>& buffer = buffers[current_stream_slot()];
    if (buffer.size() < static_cast<std::size_t>(n))
        buffer = DeviceBuffer<T>(static_cast<std::size_t>(n));
    return buffer.data();
}

/// The count of finished blocks of reduce_once_kernel in the current stream (zero between
/// reductions; one per stream, as the scratch).
inline unsigned* reduction_counter()
{
    static DeviceBuffer<unsigned> counters[max_stream_slots];
    DeviceBuffer<unsigned>& counter = counters[current_stream_slot()];
    if (counter.size() == 0)
        counter = DeviceBuffer<unsigned>(std::vector<unsigned>{0u});
    return counter.data();
}

/// n values of a device array to the host.
template <class T>
std::vector<T> scratch_to_host(const T* device, Index n)
{
    std::vector<T> host(static_cast<std::size_t>(n));
    memory::copy_to_host(host.data(), device, host.size() * sizeof(T));
    return host;
}

/// v as held by the lane offset places up in the warp (all 32 lanes take part), moved
/// as 32-bit words: exact for any T made of floats, doubles and integers.
template <class T>
__device__ T shuffle_down(T v, int offset)
{
    static_assert(sizeof(T) % sizeof(int) == 0, "shuffle_down moves 32-bit words");
    constexpr int n_words = static_cast<int>(sizeof(T) / sizeof(int));
    int words[n_words];
    __builtin_memcpy(words, &v, sizeof(T));
    for (int w = 0; w < n_words; ++w)
        words[w] = __shfl_down_sync(0xffffffffu, words[w], offset);
    __builtin_memcpy(&v, words, sizeof(T));
    return v;
}

/// v as lane 0 of the warp holds it, in every lane (all 32 take part).
template <class T>
__device__ T shuffle_from_lane0(T v)
{
    static_assert(sizeof(T) % sizeof(int) == 0, "shuffle_from_lane0 moves 32-bit words");
    constexpr int n_words = static_cast<int>(sizeof(T) / sizeof(int));
    int words[n_words];
    __builtin_memcpy(words, &v, sizeof(T));
    for (int w = 0; w < n_words; ++w)
        words[w] = __shfl_sync(0xffffffffu, words[w], 0);
    __builtin_memcpy(&v, words, sizeof(T));
    return v;
}

template <class T, int stages, class Part, class Done>
__global__ void __launch_bounds__(block_size)
    group_sums_kernel(Index n_groups, Part part, Done done)
{
    static_assert(block_size % group_lanes == 0, "a group is a whole warp of a block");
    const Index thread = static_cast<Index>(blockIdx.x) * block_size + threadIdx.x;
    const Index group = thread / group_lanes;
    // Whole warps leave together: the shuffles below need all 32 lanes.
    if (group >= n_groups)
        return;
    const int lane = static_cast<int>(threadIdx.x % group_lanes);
    T sums[stages];
#pragma unroll
    for (int s = 0; s < stages; ++s) {
        T sum = part(group, lane, s, static_cast<const T*>(sums));
        for (int offset = group_lanes / 2; offset > 0; offset /= 2)
            sum = sum + shuffle_down(sum, offset);
        // The next stage's parts, in every lane, may read this sum: lane 0's.
        sums[s] = s + 1 < stages ? shuffle_from_lane0(sum) : sum;
    }
    if (lane == 0)
        done(group, static_cast<const T*>(sums));
}

/// for_each_group_sum's f and done as a one-stage chain of group sums.
template <class F>
struct OneStagePart {
    F f;
    template <class T>
    __device__ auto operator()(Index group, int lane, int, const T*) const
    {
        return f(group, lane);
    }
};
template <class Done>
struct OneStageDone {
    Done done;
    template <class T>
    __device__ void operator()(Index group, const T* sums) const
    {
        done(group, sums[0]);
    }
};

} // namespace detail

/// For each group g < n_groups, `stages` group sums in a row, each in the order of
/// for_each_group_sum: sums[s] = the sum over the lanes of part(g, lane, s, sums), where a
/// lane's part of stage s may read sums[0 .. s-1]; then done(g, sums). A chain of
/// dependent sums of one group (the stages of a Runge-Kutta step at one node) in one
/// launch: each stage waits only for its own warp, not for a kernel of all the groups.
template <class T, int stages, class Part, class Done>
void for_each_group_sums(Index n_groups, Part part, Done done)
{
    static_assert(stages >= 1, "a chain of at least one group sum");
    if (n_groups <= 0)
        return;
    const Index n_threads = n_groups * group_lanes;
    const auto n_blocks =
        static_cast<unsigned>((n_threads + detail::block_size - 1) / detail::block_size);
    detail::group_sums_kernel<T, stages>
        <<<n_blocks, detail::block_size, 0, detail::current_stream()>>>(n_groups, part, done);
    CAPFLOW_CHECK_LAUNCH();
}

/// For each group g < n_groups: the sum of f(g, lane) over its group_lanes lanes, in a
/// fixed tree order (lane l adds lane l + 16, then l + 8, ..., the CPU backend the same),
/// passed to done(g, sum). On the GPU a group is one warp: work of a few thousand items
/// (membrane nodes) spread over 32 threads each fills the card.
template <class T, class F, class Done>
void for_each_group_sum(Index n_groups, F f, Done done)
{
    for_each_group_sums<T, 1>(n_groups, detail::OneStagePart<F>{f},
                              detail::OneStageDone<Done>{done});
}

/// One sum per segment, f(segment, i) for i < segment_length, in an order that depends
/// only on segment_length: a segment's sum is the same whichever others are computed.
template <class T, class F>
std::vector<T> segmented_reduce(Index n_segments, Index segment_length, T identity, F f)
{
    if (n_segments <= 0)
        return {};
    T* out = detail::reduction_scratch<T>(n_segments);
    detail::segmented_reduce_kernel<<<static_cast<unsigned>(n_segments), detail::block_size, 0,
                                      detail::current_stream()>>>(segment_length, identity, f, out);
    CAPFLOW_CHECK_LAUNCH();
    return detail::scratch_to_host(out, n_segments);
}

template <int min_blocks = 1, int block_threads = detail::block_size, class F>
void for_each(Index n, F f)
{
    if (n <= 0)
        return;
    const auto n_blocks = static_cast<unsigned>((n + block_threads - 1) / block_threads);
    detail::for_each_kernel<min_blocks, block_threads>
        <<<n_blocks, block_threads, 0, detail::current_stream()>>>(n, f);
    CAPFLOW_CHECK_LAUNCH();
}

template <class T, class F>
T reduce(Index n, T identity, F f)
{
    if (n <= 0)
        return identity;
    Index n_blocks = (n + detail::block_size - 1) / detail::block_size;
    if (n_blocks > detail::max_reduce_blocks)
        n_blocks = detail::max_reduce_blocks;
    T* partial = detail::reduction_scratch<T>(n_blocks);
    detail::reduce_kernel<<<static_cast<unsigned>(n_blocks), detail::block_size, 0,
                            detail::current_stream()>>>(n, identity, f, partial);
    CAPFLOW_CHECK_LAUNCH();
    const std::vector<T> host = detail::scratch_to_host(partial, n_blocks);
    T sum = identity;
    for (const T& value : host)
        sum = sum + value;
    return sum;
}

/// A reduction the host collects later: start() queues it behind the work already queued;
/// its last block writes the result into mapped host memory as well as onto the device;
/// value() waits for it.
/// Work the host queues in between keeps the device busy while the host waits, so a
/// per-step reduction whose result is needed only at the next step costs no idle gap.
template <class T>
class PendingSum {
public:
    PendingSum()
    {
        m_device = reduction_result();
        // Mapped: the reduction's last block writes the sum here itself, so no copy
        // waits in the stream behind it.
        CAPFLOW_CUDA_CHECK(
            cudaHostAlloc(reinterpret_cast<void**>(&m_host), sizeof(T), cudaHostAllocMapped));
        CAPFLOW_CUDA_CHECK(
            cudaHostGetDevicePointer(reinterpret_cast<void**>(&m_host_on_device), m_host, 0));
        CAPFLOW_CUDA_CHECK(cudaEventCreateWithFlags(&m_done, cudaEventDisableTiming));
    }
    ~PendingSum()
    {
        cudaFreeHost(m_host);
        cudaEventDestroy(m_done);
        cudaFree(m_device);
    }
    PendingSum(const PendingSum&) = delete;
    PendingSum& operator=(const PendingSum&) = delete;

    template <class F>
    void start(Index n, T identity, F f);
    /// The sum of the last start(); waits for it.
    T value() const
    {
        CAPFLOW_CUDA_CHECK(cudaEventSynchronize(m_done));
        return *m_host;
    }
    /// The sum as a backend scalar, for kernels queued after start() (no wait).
    const T* device_value() const { return m_device; }

private:
    static T* reduction_result()
    {
        void* p = nullptr;
        CAPFLOW_CUDA_CHECK(cudaMalloc(&p, sizeof(T)));
        return static_cast<T*>(p);
    }
    T* m_device = nullptr;
    T* m_host = nullptr;
    T* m_host_on_device = nullptr; ///< m_host as kernels address it
    cudaEvent_t m_done{};
};

/// The sum of reduce(n, identity, f) written to *result, a backend scalar, without a
/// return to the host: kernels that read it next stay queued behind it. One launch (the
/// last block adds the partials); *mirror, where given, gets the sum too.
template <class T, class F>
void reduce_into(Index n, T identity, F f, T* result, T* mirror = nullptr)
{
    Index n_blocks = (n + detail::block_size - 1) / detail::block_size;
    if (n_blocks > detail::max_reduce_blocks)
        n_blocks = detail::max_reduce_blocks;
    if (n_blocks < 1)
        n_blocks = 1;
    T* partial = detail::reduction_scratch<T>(n_blocks);
    detail::reduce_once_kernel<<<static_cast<unsigned>(n_blocks), detail::block_size, 0,
                                 detail::current_stream()>>>(
        n, identity, f, partial, detail::reduction_counter(), result, mirror);
    CAPFLOW_CHECK_LAUNCH();
}

template <class T>
template <class F>
void PendingSum<T>::start(Index n, T identity, F f)
{
    reduce_into(n, identity, f, m_device, m_host_on_device);
    CAPFLOW_CUDA_CHECK(cudaEventRecord(m_done, detail::current_stream()));
}

#else

template <int min_blocks = 1, int block_threads = 256, class F>
void for_each(Index n, F f)
{
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i)
        f(i);
}

template <class T, int stages, class Part, class Done>
void for_each_group_sums(Index n_groups, Part part, Done done)
{
    static_assert(stages >= 1, "a chain of at least one group sum");
    // The GPU's shuffle tree, lane by lane: the same sums bitwise.
#pragma omp parallel for schedule(static)
    for (Index g = 0; g < n_groups; ++g) {
        T sums[stages];
        for (int s = 0; s < stages; ++s) {
            T lanes[group_lanes];
            for (int lane = 0; lane < group_lanes; ++lane)
                lanes[lane] = part(g, lane, s, static_cast<const T*>(sums));
            for (int offset = group_lanes / 2; offset > 0; offset /= 2)
                for (int lane = 0; lane < offset; ++lane)
                    lanes[lane] = lanes[lane] + lanes[lane + offset];
            sums[s] = lanes[0];
        }
        done(g, static_cast<const T*>(sums));
    }
}

template <class T, class F, class Done>
void for_each_group_sum(Index n_groups, F f, Done done)
{
    for_each_group_sums<T, 1>(
        n_groups, [&](Index g, int lane, int, const T*) { return f(g, lane); },
        [&](Index g, const T* sums) { done(g, sums[0]); });
}

template <class T, class F>
std::vector<T> segmented_reduce(Index n_segments, Index segment_length, T identity, F f)
{
    // Each segment summed in index order by one thread: independent of the thread count.
    std::vector<T> out(static_cast<std::size_t>(n_segments > 0 ? n_segments : 0), identity);
#pragma omp parallel for schedule(static)
    for (Index s = 0; s < n_segments; ++s) {
        T sum = identity;
        for (Index i = 0; i < segment_length; ++i)
            sum = sum + f(s, i);
        out[static_cast<std::size_t>(s)] = sum;
    }
    return out;
}

template <class T, class F>
T reduce(Index n, T identity, F f)
{
    // Fixed chunks summed in index order, their sums added in chunk order: the result
    // depends on n alone, not on the thread count (a run repeats bitwise on any number
    // of cores).
    constexpr Index chunk = 4096;
    const Index n_chunks = n > 0 ? (n + chunk - 1) / chunk : 0;
    std::vector<T> partial(static_cast<std::size_t>(n_chunks), identity);
#pragma omp parallel for schedule(static)
    for (Index c = 0; c < n_chunks; ++c) {
        const Index end = std::min(n, (c + 1) * chunk);
        T sum = identity;
        for (Index i = c * chunk; i < end; ++i)
            sum = sum + f(i);
        partial[static_cast<std::size_t>(c)] = sum;
    }
    T sum = identity;
    for (const T& value : partial)
        sum = sum + value;
    return sum;
}

/// The sum of reduce(n, identity, f) written to *result, a backend scalar.
template <class T, class F>
void reduce_into(Index n, T identity, F f, T* result)
{
    *result = reduce(n, identity, f);
}

/// A reduction the host collects later (the CUDA backend queues it); here it is
/// computed at start().
template <class T>
class PendingSum {
public:
    template <class F>
    void start(Index n, T identity, F f)
    {
        m_value = reduce(n, identity, f);
    }
    T value() const { return m_value; }
    const T* device_value() const { return &m_value; }

private:
    T m_value{};
};

#endif

/// Sets n elements of a backend array to value.
template <class T>
void fill(T* data, Index n, T value)
{
    for_each(n, [=] CAPFLOW_LAMBDA(Index i) { data[i] = value; });
}

} // namespace capflow
