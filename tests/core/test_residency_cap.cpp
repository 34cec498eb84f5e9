// The residency cap: the shared memory it asks for holds a kernel to the blocks asked.
#include "capflow/core/residency_cap.hpp"

#include "capflow/core/launch.hpp"

#include <gtest/gtest.h>

#if defined(CAPFLOW_USE_CUDA)
#include <cuda_runtime.h>
#endif

#include <cstddef>

namespace capflow {
namespace {

TEST(ResidencyCap, SharedMemoryFitsTheAskedBlocksAndNotOneMore)
{
    // H100 / H200 (228 KB a multiprocessor, 1 KB reserved a block) and an A100-like
    // 164 KB, with an eighth kept free: `blocks` fit, one more does not, and up to 6
    // blocks the eighth stays free (from 7 on it would hold an eighth block).
    for (const std::size_t total : {std::size_t{233472}, std::size_t{167936}})
        for (int blocks = 1; blocks <= 8; ++blocks) {
            const std::size_t kept = total / 8, reserved = 1024;
            const std::size_t bytes =
                detail::residency_cap_bytes_for(blocks, total, reserved, kept);
            ASSERT_GT(bytes, 0u) << blocks << " blocks";
            const std::size_t per_block = bytes + reserved;
            EXPECT_LE(static_cast<std::size_t>(blocks) * per_block + (blocks <= 6 ? kept : 0),
                      total);
            EXPECT_GT(static_cast<std::size_t>(blocks + 1) * per_block, total);
        }
    EXPECT_EQ(detail::residency_cap_bytes_for(0, 233472, 1024, 29184), 0u);
    EXPECT_EQ(detail::residency_cap_bytes_for(3, 1000, 1024, 2000), 0u);
}

TEST(ResidencyCap, AsksOnlyWhileAlive)
{
    EXPECT_EQ(detail::residency_cap_bytes(), 0u);
    {
        const ResidencyCap cap(3);
#if defined(CAPFLOW_USE_CUDA)
        EXPECT_GT(detail::residency_cap_bytes(), 0u);
#else
        EXPECT_EQ(detail::residency_cap_bytes(), 0u);
#endif
        {
            const ResidencyCap none(0);
            EXPECT_EQ(detail::residency_cap_bytes(), detail::residency_cap_bytes());
        }
    }
    EXPECT_EQ(detail::residency_cap_bytes(), 0u);
}

#if defined(CAPFLOW_USE_CUDA)
/// A kernel body of few registers: without the cap 8 blocks of 256 fit (2048 threads).
struct CountUp {
    int* data;
    __device__ void operator()(Index i) const { data[i] += 1; }
};

TEST(ResidencyCap, HoldsTheKernelToTheAskedBlocksOnTheDevice)
{
    const auto kernel = detail::for_each_kernel<1, 256, CountUp>;
    int free_blocks = 0;
    ASSERT_EQ(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&free_blocks, kernel, 256, 0),
              cudaSuccess);
    ASSERT_GE(free_blocks, 4);
    for (const int blocks : {3, 2}) {
        const ResidencyCap cap(blocks);
        const auto bytes = detail::residency_cap_bytes();
        ASSERT_EQ(cudaFuncSetAttribute(kernel, cudaFuncAttributeMaxDynamicSharedMemorySize,
                                       static_cast<int>(bytes)),
                  cudaSuccess);
        int resident = 0;
        ASSERT_EQ(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&resident, kernel, 256, bytes),
                  cudaSuccess);
        EXPECT_EQ(resident, blocks);
        // And the launch itself runs with it.
        DeviceBuffer<int> data(std::vector<int>(1000, 1));
        for_each(1000, CountUp{data.data()});
        EXPECT_EQ(data.to_host(), std::vector<int>(1000, 2));
    }
}
#endif

} // namespace
} // namespace capflow
