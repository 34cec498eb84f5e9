#include "capflow/core/multiprocessor_partition.hpp"

#include "capflow/core/device_buffer.hpp"
#include "capflow/core/launch.hpp"

#include <algorithm>
#include <set>
#include <vector>

#if defined(CAPFLOW_USE_CUDA)
#include <cuda.h>
#endif

namespace capflow {

#if defined(CAPFLOW_USE_CUDA)

struct MultiprocessorPartition::Contexts {
    CUgreenCtx coupling{}, fluid{};
    ~Contexts()
    {
        if (coupling)
            cuGreenCtxDestroy(coupling);
        if (fluid)
            cuGreenCtxDestroy(fluid);
    }
};

namespace {

/// "call: CUDA_ERROR_NAME" where a driver call failed, empty where it succeeded.
std::string failure(const char* call, CUresult result)
{
    if (result == CUDA_SUCCESS)
        return {};
    const char* name = nullptr;
    cuGetErrorName(result, &name);
    return std::string(call) + ": " + (name ? name : "unknown error");
}

/// The distinct multiprocessors that blocks of a kernel wide enough to fill the device
/// ran on in the current stream: at most the stream's share.
int multiprocessors_used()
{
    constexpr Index n_blocks = 4096;
    DeviceBuffer<unsigned> where(static_cast<std::size_t>(n_blocks));
    unsigned* sm = where.data();
    for_each(n_blocks * 256, [=] CAPFLOW_LAMBDA(Index i) {
        if (i % 256 != 0)
            return;
        unsigned id = 0;
#if defined(__CUDA_ARCH__)
        asm volatile("mov.u32 %0, %%smid;" : "=r"(id));
#endif
        sm[i / 256] = id;
    });
    CAPFLOW_CUDA_CHECK(cudaStreamSynchronize(detail::current_stream()));
    const std::vector<unsigned> ids = where.to_host();
    return static_cast<int>(std::set<unsigned>(ids.begin(), ids.end()).size());
}

/// The device's multiprocessors as one resource; its smCount is 0 where the driver has none
/// to give.
CUdevResource device_multiprocessors(CUdevice& device, std::string& why_not)
{
    int device_index = 0;
    CAPFLOW_CUDA_CHECK(cudaGetDevice(&device_index));
    CAPFLOW_CUDA_CHECK(cudaFree(nullptr)); // the primary context exists before the split
    CUdevResource all{};
    if (!(why_not = failure("cuDeviceGet", cuDeviceGet(&device, device_index))).empty() ||
        !(why_not = failure("cuDeviceGetDevResource",
                            cuDeviceGetDevResource(device, &all, CU_DEV_RESOURCE_TYPE_SM)))
             .empty())
        all.sm.smCount = 0;
    return all;
}

} // namespace

int MultiprocessorPartition::most_for_coupling()
{
    CUdevice device{};
    std::string why_not;
    const CUdevResource all = device_multiprocessors(device, why_not);
    return std::max(0,
                    static_cast<int>(all.sm.smCount) - static_cast<int>(all.sm.minSmPartitionSize));
}

std::unique_ptr<MultiprocessorPartition> MultiprocessorPartition::make(int coupling_multiprocessors,
                                                                       std::string& why_not)
{
    CUdevice device{};
    CUdevResource all = device_multiprocessors(device, why_not), share{}, rest{};
    if (all.sm.smCount == 0)
        return nullptr;
    unsigned n_groups = 1;
    const int n_all = static_cast<int>(all.sm.smCount);
    const int least = static_cast<int>(all.sm.minSmPartitionSize);
    if (coupling_multiprocessors < 1 || coupling_multiprocessors > n_all - least) {
        why_not = "the device has " + std::to_string(n_all) + " multiprocessors and splits off " +
                  std::to_string(least) + " at least: ask for 1 to " +
                  std::to_string(n_all - least);
        return nullptr;
    }
    if (!(why_not =
              failure("cuDevSmResourceSplitByCount",
                      cuDevSmResourceSplitByCount(&share, &n_groups, &all, &rest, 0,
                                                  static_cast<unsigned>(coupling_multiprocessors))))
             .empty())
        return nullptr;
    if (n_groups != 1 || rest.sm.smCount == 0) {
        why_not = "the split left no multiprocessors for the fluid";
        return nullptr;
    }
    std::unique_ptr<MultiprocessorPartition> p(new MultiprocessorPartition);
    p->m_contexts = std::make_unique<Contexts>();
    CUdevResourceDesc share_desc{}, rest_desc{};
    if (!(why_not = failure("cuDevResourceGenerateDesc",
                            cuDevResourceGenerateDesc(&share_desc, &share, 1)))
             .empty() ||
        !(why_not =
              failure("cuDevResourceGenerateDesc", cuDevResourceGenerateDesc(&rest_desc, &rest, 1)))
             .empty() ||
        !(why_not =
              failure("cuGreenCtxCreate", cuGreenCtxCreate(&p->m_contexts->coupling, share_desc,
                                                           device, CU_GREEN_CTX_DEFAULT_STREAM)))
             .empty() ||
        !(why_not =
              failure("cuGreenCtxCreate", cuGreenCtxCreate(&p->m_contexts->fluid, rest_desc, device,
                                                           CU_GREEN_CTX_DEFAULT_STREAM)))
             .empty())
        return nullptr;
    int lowest = 0, highest = 0;
    CAPFLOW_CUDA_CHECK(cudaDeviceGetStreamPriorityRange(&lowest, &highest));
    CUstream coupling{}, fluid{};
    if (!(why_not = failure("cuGreenCtxStreamCreate",
                            cuGreenCtxStreamCreate(&coupling, p->m_contexts->coupling,
                                                   CU_STREAM_NON_BLOCKING, highest)))
             .empty())
        return nullptr;
    p->m_coupling_stream = std::make_unique<Stream>(coupling);
    if (!(why_not = failure(
              "cuGreenCtxStreamCreate",
              cuGreenCtxStreamCreate(&fluid, p->m_contexts->fluid, CU_STREAM_NON_BLOCKING, lowest)))
             .empty())
        return nullptr;
    p->m_fluid_stream = std::make_unique<Stream>(fluid);
    p->m_coupling_count = static_cast<int>(share.sm.smCount);
    p->m_fluid_count = static_cast<int>(rest.sm.smCount);
    // A kernel launched through the runtime into each stream must run, and on its share only.
    try {
        {
            const StreamScope in(*p->m_coupling_stream);
            p->m_coupling_seen = multiprocessors_used();
        }
        const StreamScope in(*p->m_fluid_stream);
        p->m_fluid_seen = multiprocessors_used();
    } catch (const Error& e) {
        why_not = std::string("a kernel in the split's streams failed: ") + e.what();
        cudaGetLastError();
        return nullptr;
    }
    if (p->m_coupling_seen > p->m_coupling_count || p->m_fluid_seen > p->m_fluid_count) {
        why_not = "the streams ran on " + std::to_string(p->m_coupling_seen) + " and " +
                  std::to_string(p->m_fluid_seen) + " multiprocessors, more than the split's " +
                  std::to_string(p->m_coupling_count) + " and " + std::to_string(p->m_fluid_count);
        return nullptr;
    }
    return p;
}

#else

struct MultiprocessorPartition::Contexts {};

int MultiprocessorPartition::most_for_coupling()
{
    return 0;
}

std::unique_ptr<MultiprocessorPartition> MultiprocessorPartition::make(int, std::string& why_not)
{
    why_not = "the CPU backend runs every stage on the host's threads, one after the other";
    return nullptr;
}

#endif

MultiprocessorPartition::~MultiprocessorPartition() = default;

} // namespace capflow
