// The split of the multiprocessors: where it is made, each stream runs on its share only,
// and work in the two streams ordered by events sees the other's results.
#include "capflow/core/device_buffer.hpp"
#include "capflow/core/launch.hpp"
#include "capflow/core/multiprocessor_partition.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace capflow {
namespace {

void fill_with_index(int* data, Index n)
{
    for_each(n, [=] CAPFLOW_LAMBDA(Index i) { data[i] = static_cast<int>(i); });
}

void double_each(const int* in, int* out, Index n)
{
    for_each(n, [=] CAPFLOW_LAMBDA(Index i) { out[i] = 2 * in[i]; });
}

TEST(MultiprocessorPartition, SplitsTheDeviceOrSaysWhyNot)
{
    std::string why_not;
    const auto partition = MultiprocessorPartition::make(16, why_not);
    if (!partition) {
        // The CPU backend, or a driver without green contexts: the reason is given.
        EXPECT_FALSE(why_not.empty());
        GTEST_SKIP() << "no split: " << why_not;
    }
    EXPECT_GE(partition->coupling_multiprocessors(), 16);
    EXPECT_GT(partition->fluid_multiprocessors(), 0);
    EXPECT_LE(partition->coupling_multiprocessors_seen(), partition->coupling_multiprocessors());
    EXPECT_LE(partition->fluid_multiprocessors_seen(), partition->fluid_multiprocessors());
    // The probe is 4,096 blocks: it reaches every multiprocessor of its share.
    EXPECT_EQ(partition->coupling_multiprocessors_seen(), partition->coupling_multiprocessors());

    // A large fill in the fluid's stream, then its result read in the coupling's stream
    // after an event: unordered, the doubling would read the buffer's zeros.
    constexpr Index n = 1 << 24;
    DeviceBuffer<int> a(static_cast<std::size_t>(n)), b(static_cast<std::size_t>(n));
    fill(a.data(), n, 0);
    StreamEvent zeroed, filled;
    zeroed.record();
    {
        const StreamScope in(partition->fluid_stream());
        zeroed.wait();
        fill_with_index(a.data(), n);
        filled.record();
    }
    std::vector<int> doubled;
    {
        const StreamScope in(partition->coupling_stream());
        filled.wait();
        double_each(a.data(), b.data(), n);
        doubled = b.to_host();
    }
    for (Index i = 0; i < n; i += 4097)
        ASSERT_EQ(doubled[static_cast<std::size_t>(i)], 2 * static_cast<int>(i)) << "at " << i;
}

TEST(MultiprocessorPartition, RefusesMoreThanTheDeviceCanSplitOff)
{
    std::string why_not;
    EXPECT_EQ(MultiprocessorPartition::make(100000, why_not), nullptr);
    EXPECT_FALSE(why_not.empty());
}

} // namespace
} // namespace capflow
