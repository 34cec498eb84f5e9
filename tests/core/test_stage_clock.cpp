// The stage clock: stages in the order first marked, one time per step each, medians.
#include "capflow/core/device_buffer.hpp"
#include "capflow/core/launch.hpp"
#include "capflow/core/stopwatch.hpp"

#include <gtest/gtest.h>

namespace capflow {
namespace {

void touch(double* data, Index n, int passes)
{
    for_each(n, [=] CAPFLOW_LAMBDA(Index i) {
        double v = data[i];
        for (int p = 0; p < passes; ++p)
            v = v * 0.999 + 1.0;
        data[i] = v;
    });
}

TEST(StageClock, TimesEachStageOfEveryStep)
{
    constexpr Index n = 1 << 15;
    DeviceBuffer<double> data(static_cast<std::size_t>(n));
    fill(data.data(), n, 0.0);
    StageClock clock;
    for (int step = 0; step < 5; ++step) {
        clock.begin();
        touch(data.data(), n, 1);
        clock.mark("short");
        touch(data.data(), n, 20000);
        clock.mark("long");
        if (step % 2 == 0) {
            touch(data.data(), n, 1);
            clock.mark("every other step");
        }
    }
    // The five steps are collected at once, as bench does after its timed steps.
    clock.finish();
    const auto medians = clock.medians();
    ASSERT_EQ(medians.size(), 3u);
    EXPECT_EQ(medians[0].first, "short");
    EXPECT_EQ(medians[1].first, "long");
    EXPECT_EQ(medians[2].first, "every other step");
    for (const auto& [name, seconds] : medians)
        EXPECT_GT(seconds, 0.0) << name;
    // 20,000 dependent multiply-adds a value against one: on either backend the long
    // stage takes 10 to 1,000 times the short one (GPU: ~60 us against a launch's few;
    // CPU: ~0.5 s against ~0.1 ms), far beyond timer noise.
    EXPECT_GT(medians[1].second, 3.0 * medians[0].second);
}

} // namespace
} // namespace capflow
