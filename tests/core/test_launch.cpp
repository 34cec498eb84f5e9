// The launch layer: every index visited once, reductions exact and repeatable.
#include "capflow/core/device_buffer.hpp"
#include "capflow/core/launch.hpp"
#include "capflow/core/stream.hpp"

#include <gtest/gtest.h>

#if !defined(CAPFLOW_USE_CUDA)
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace capflow {
namespace {

// nvcc accepts device lambdas only in functions with public access, not in the
// private TestBody of a gtest class: the kernels under test live in free functions.
void add_pattern(int* data, Index n)
{
    for_each(n, [=] CAPFLOW_LAMBDA(Index i) { data[i] += 7 + static_cast<int>(i % 1000); });
}

/// Group g's lanes hold 1e16 (lane 0) and ones: the sum depends on the order of the adds.
std::vector<double> group_sums(Index n_groups)
{
    DeviceBuffer<double> out(static_cast<std::size_t>(n_groups));
    double* o = out.data();
    for_each_group_sum<double>(
        n_groups,
        [=] CAPFLOW_LAMBDA(Index g, int lane) {
            return lane == 0 ? 1e16 : static_cast<double>(1 + g % 2);
        },
        [=] CAPFLOW_LAMBDA(Index g, double sum) { o[g] = sum; });
    return out.to_host();
}

double sum_of_indices(Index n)
{
    return reduce(n, 0.0, [=] CAPFLOW_LAMBDA(Index i) { return static_cast<double>(i); });
}

double harmonic_sum(Index n)
{
    return reduce(n, 0.0,
                  [=] CAPFLOW_LAMBDA(Index i) { return 1.0 / (1.0 + static_cast<double>(i)); });
}

/// Sum of the indices left on the device by reduce_into, then copied back.
double sum_of_indices_on_device(Index n)
{
    DeviceBuffer<double> result(1);
    reduce_into(
        n, 0.0, [=] CAPFLOW_LAMBDA(Index i) { return static_cast<double>(i); }, result.data());
    return result.to_host()[0];
}

/// Smallest and largest of a pattern: a monoid under + for reduce.
struct Range {
    double low, high;
    CAPFLOW_HD Range operator+(const Range& o) const
    {
        return {low < o.low ? low : o.low, high > o.high ? high : o.high};
    }
};

Range pending_range(const DeviceBuffer<double>& values, DeviceBuffer<double>& later)
{
    const double* v = values.data();
    PendingSum<Range> pending;
    pending.start(static_cast<Index>(values.size()), Range{1e300, -1e300},
                  [=] CAPFLOW_LAMBDA(Index i) {
                      return Range{v[i], v[i]};
                  });
    // Work queued after start() must not change what the pending sum reads.
    double* w = later.data();
    for_each(static_cast<Index>(later.size()), [=] CAPFLOW_LAMBDA(Index i) { w[i] = -5.0; });
    return pending.value();
}

/// A long kernel chain in a scoped stream, then a sum over its result in the default
/// stream that waits only through an event, while both streams also reduce at once
/// (each stream has its own scratch). Returns {sum of b, sum in the stream, sum here}.
std::vector<double> two_streams(Index n)
{
    DeviceBuffer<double> a(static_cast<std::size_t>(n)), b(static_cast<std::size_t>(n));
    DeviceBuffer<double> sums(2);
    double *pa = a.data(), *pb = b.data(), *ps = sums.data();
    fill(pb, n, 0.0);
    const Stream side(true);
    StreamEvent filled;
    {
        const StreamScope in(side);
        // Several passes, so that the default stream would overtake them without the event.
        for (int pass = 0; pass < 8; ++pass)
            for_each(n,
                     [=] CAPFLOW_LAMBDA(Index i) { pa[i] = static_cast<double>(i % 97) + pass; });
        reduce_into(
            n, 0.0, [=] CAPFLOW_LAMBDA(Index i) { return static_cast<double>(i % 89); }, ps);
        filled.record();
    }
    reduce_into(
        n, 0.0, [=] CAPFLOW_LAMBDA(Index i) { return static_cast<double>(i % 83); }, ps + 1);
    filled.wait();
    for_each(n, [=] CAPFLOW_LAMBDA(Index i) { pb[i] = 2.0 * pa[i]; });
    const std::vector<double> s = sums.to_host();
    return {reduce(n, 0.0, [=] CAPFLOW_LAMBDA(Index i) { return pb[i]; }), s[0], s[1]};
}

/// Values written in a scoped stream and copied back inside its scope.
std::vector<int> copied_in_scope(Index n)
{
    const Stream side(false);
    const StreamScope in(side);
    DeviceBuffer<int> out(static_cast<std::size_t>(n));
    int* o = out.data();
    for_each(n, [=] CAPFLOW_LAMBDA(Index i) { o[i] = static_cast<int>(3 * i); });
    return out.to_host();
}

/// Sum over i < n of (i mod m), exactly.
double sum_of_residues(Index n, Index m)
{
    const Index full = n / m, rest = n % m;
    return static_cast<double>(full * m * (m - 1) / 2 + rest * (rest - 1) / 2);
}

TEST(Launch, ForEachVisitsEveryIndexOnce)
{
    const Index n = 100003; // not a multiple of any block size
    std::vector<int> poison(n, -7);
    DeviceBuffer<int> out(poison);
    add_pattern(out.data(), n);
    const std::vector<int> host = out.to_host();
    for (Index i = 0; i < n; ++i)
        ASSERT_EQ(host[i], static_cast<int>(i % 1000)) << "index " << i;
}

TEST(Launch, ReduceSumsIntegersExactly)
{
    // Integers below 2^53 add exactly in double, in any order: the sum must be exact.
    const Index n = 1 << 20;
    const double sum = sum_of_indices(n);
    EXPECT_EQ(sum, 0.5 * static_cast<double>(n) * static_cast<double>(n - 1));
}

TEST(Launch, ReduceRepeatsBitwise)
{
    // Non-associative sums must still repeat bitwise: the summation order is fixed.
    const Index n = 777777;
    const double first = harmonic_sum(n);
    const double second = harmonic_sum(n);
    EXPECT_EQ(first, second);
    EXPECT_NEAR(first, 14.14143, 1e-4); // harmonic number H_n = ln n + 0.5772 + 1/(2n)
}

#if !defined(CAPFLOW_USE_CUDA)
TEST(Launch, ReduceIsTheSameBitwiseOnAnyThreadCount)
{
    // The harmonic sum is not associative in floating point: chunking by thread would
    // change its last bits between 1 and 3 threads; fixed chunks must not.
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const double one = harmonic_sum(777777);
    omp_set_num_threads(3);
    const double three = harmonic_sum(777777);
    omp_set_num_threads(threads);
    EXPECT_EQ(one, three);
}
#endif

TEST(Launch, ReduceIntoLeavesTheExactSumOnTheDevice)
{
    // As for reduce: integers add exactly in any order, here also across the two kernels.
    const Index n = 300001; // more blocks than the partial-sum kernel has threads
    EXPECT_EQ(sum_of_indices_on_device(n),
              0.5 * static_cast<double>(n) * static_cast<double>(n - 1));
    EXPECT_EQ(sum_of_indices_on_device(1), 0.0);
}

#if defined(CAPFLOW_USE_CUDA)
/// The harmonic sum left on the device by reduce_into.
double harmonic_sum_on_device(Index n)
{
    DeviceBuffer<double> result(1);
    reduce_into(
        n, 0.0, [=] CAPFLOW_LAMBDA(Index i) { return 1.0 / (1.0 + static_cast<double>(i)); },
        result.data());
    return result.to_host()[0];
}

/// The tree of the GPU's block_sum over 256 values, on the host.
double block_tree(std::vector<double> v)
{
    for (std::size_t stride = v.size() / 2; stride > 0; stride /= 2)
        for (std::size_t t = 0; t < stride; ++t)
            v[t] = v[t] + v[t + stride];
    return v[0];
}

TEST(Launch, ReduceIntoAddsInTheBlocksThenPartialsOrder)
{
    // Each of the 1024 blocks sums its grid-strided terms and its tree; the partials are
    // added in the same two stages by one block. Emulated here term by term, the sum must
    // come out bitwise: the harmonic terms round differently in any other order, so a
    // change in how the reduction is launched (one kernel instead of two, say) must keep
    // this order. Three reductions in a row: no state carries over from one to the next.
    const Index n = 1000003, threads = 256, blocks = 1024;
    const auto term = [](Index i) {
        return 1.0 / (1.0 + static_cast<double>(i));
    };
    std::vector<double> partial(static_cast<std::size_t>(blocks));
    for (Index b = 0; b < blocks; ++b) {
        std::vector<double> lane(static_cast<std::size_t>(threads), 0.0);
        for (Index t = 0; t < threads; ++t)
            for (Index i = b * threads + t; i < n; i += blocks * threads)
                lane[static_cast<std::size_t>(t)] += term(i);
        partial[static_cast<std::size_t>(b)] = block_tree(lane);
    }
    std::vector<double> lane(static_cast<std::size_t>(threads), 0.0);
    for (Index t = 0; t < threads; ++t)
        for (Index i = t; i < blocks; i += threads)
            lane[static_cast<std::size_t>(t)] += partial[static_cast<std::size_t>(i)];
    const double expected = block_tree(lane);
    for (int repeat = 0; repeat < 3; ++repeat)
        EXPECT_EQ(harmonic_sum_on_device(n), expected) << "reduction " << repeat;
}
#endif

TEST(Launch, GroupSumsAddTheLanesInTheWarpTreeOrder)
{
    // Lane l adds lane l + 16, then l + 8, 4, 2, 1. With 1e16 in lane 0 (spacing 2 there)
    // and c in the others, the tree gives 1e16 + c + 2c + 4c + 8c + 16c rounded at each
    // step: 1e16 + 30 for c = 1 (a sum in lane order gives 1e16, the exact one 1e16 + 31),
    // 1e16 + 62 for c = 2 (exact). Every backend must give these bits. 1001 groups: the
    // last block is partly empty.
    const std::vector<double> sums = group_sums(1001);
    ASSERT_EQ(sums.size(), 1001u);
    for (std::size_t g = 0; g < sums.size(); ++g)
        ASSERT_EQ(sums[g], g % 2 == 0 ? 1e16 + 30.0 : 1e16 + 62.0) << "group " << g;
}

TEST(Launch, PendingSumReturnsTheRangeOfItsStart)
{
    std::vector<double> host(5000);
    for (std::size_t i = 0; i < host.size(); ++i)
        host[i] = std::sin(0.01 * static_cast<double>(i)) * (1.0 + 1e-3 * static_cast<double>(i));
    const DeviceBuffer<double> values(host);
    DeviceBuffer<double> later(1 << 20);
    const Range r = pending_range(values, later);
    EXPECT_EQ(r.low, *std::min_element(host.begin(), host.end()));
    EXPECT_EQ(r.high, *std::max_element(host.begin(), host.end()));
}

TEST(Streams, EventsOrderWorkAcrossStreamsAndReductionsDoNotShareScratch)
{
    const Index n = 1 << 22; // long enough for the default stream to overtake an unordered chain
    const std::vector<double> r = two_streams(n);
    // The last pass wrote (i mod 97) + 7: b sums to twice that.
    EXPECT_EQ(r[0], 2.0 * (sum_of_residues(n, 97) + 7.0 * static_cast<double>(n)));
    EXPECT_EQ(r[1], sum_of_residues(n, 89));
    EXPECT_EQ(r[2], sum_of_residues(n, 83));
}

TEST(Streams, CopiesInAScopeWaitForThatStreamsWork)
{
    const Index n = 100003;
    const std::vector<int> host = copied_in_scope(n);
    for (Index i = 0; i < n; ++i)
        ASSERT_EQ(host[i], static_cast<int>(3 * i)) << "index " << i;
}

TEST(DeviceBuffer, RoundTripAndMove)
{
    std::vector<double> values(1000);
    std::iota(values.begin(), values.end(), 0.5);
    DeviceBuffer<double> a(values);
    DeviceBuffer<double> b(std::move(a));
    EXPECT_TRUE(a.empty());
    EXPECT_EQ(b.to_host(), values);
    DeviceBuffer<double> c(values.size());
    c.copy_from(b);
    EXPECT_EQ(c.to_host(), values);
}

} // namespace
} // namespace capflow
