#include "capflow/core/multiprocessor_partition.hpp"

#include "capflow/core/device_buffer.hpp"
#include "capflow/core/launch.hpp"

#include <algorithm>
#include <set>
#include <vector>

#if defined(CAPFLOW_USE_CUDA)
#include <cuda.h>
#include <cudaTypedefs.h>
#endif

namespace capflow {

#if defined(CAPFLOW_USE_CUDA)

namespace {

/// The driver functions the split needs, found through the runtime (cudaGetDriverEntryPoint
/// ByVersion): linking libcuda itself would tie every binary to a machine with a driver,
/// and the build machines have none.
struct Driver {
    PFN_cuGetErrorName_v6000 get_error_name = nullptr;
    PFN_cuDeviceGet_v2000 device_get = nullptr;
    PFN_cuDeviceGetDevResource_v12040 device_get_resource = nullptr;
    PFN_cuDevSmResourceSplitByCount_v12040 split_by_count = nullptr;
    PFN_cuDevResourceGenerateDesc_v12040 generate_desc = nullptr;
    PFN_cuGreenCtxCreate_v12040 green_create = nullptr;
    PFN_cuGreenCtxDestroy_v12040 green_destroy = nullptr;
    PFN_cuGreenCtxStreamCreate_v12050 green_stream_create = nullptr;
    std::string missing; ///< the first function the driver lacks; empty: all found
};

template <class F>
void find_entry(const char* symbol, unsigned version, F& function, std::string& missing)
{
    void* address = nullptr;
    cudaDriverEntryPointQueryResult found{};
    if (cudaGetDriverEntryPointByVersion(symbol, &address, version, cudaEnableDefault, &found) !=
            cudaSuccess ||
        found != cudaDriverEntryPointSuccess || address == nullptr) {
        cudaGetLastError();
        if (missing.empty())
            missing = symbol;
        return;
    }
    function = reinterpret_cast<F>(address);
}

const Driver& driver()
{
    static const Driver d = [] {
        Driver r;
        find_entry("cuGetErrorName", 6000, r.get_error_name, r.missing);
        find_entry("cuDeviceGet", 2000, r.device_get, r.missing);
        find_entry("cuDeviceGetDevResource", 12040, r.device_get_resource, r.missing);
        find_entry("cuDevSmResourceSplitByCount", 12040, r.split_by_count, r.missing);
        find_entry("cuDevResourceGenerateDesc", 12040, r.generate_desc, r.missing);
        find_entry("cuGreenCtxCreate", 12040, r.green_create, r.missing);
        find_entry("cuGreenCtxDestroy", 12040, r.green_destroy, r.missing);
        find_entry("cuGreenCtxStreamCreate", 12050, r.green_stream_create, r.missing);
        return r;
    }();
    return d;
}

} // namespace

struct MultiprocessorPartition::Contexts {
    CUgreenCtx coupling{}, fluid{};
    ~Contexts()
    {
        if (coupling)
            driver().green_destroy(coupling);
        if (fluid)
            driver().green_destroy(fluid);
    }
};

namespace {

/// "call: CUDA_ERROR_NAME" where a driver call failed, empty where it succeeded.
std::string failure(const char* call, CUresult result)
{
    if (result == CUDA_SUCCESS)
        return {};
    const char* name = nullptr;
    driver().get_error_name(result, &name);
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
    const Driver& d = driver();
    if (!d.missing.empty()) {
        why_not = "the driver has no " + d.missing + " (green contexts need CUDA 12.5 or later)";
        return all;
    }
    if (!(why_not = failure("cuDeviceGet", d.device_get(&device, device_index))).empty() ||
        !(why_not = failure("cuDeviceGetDevResource",
                            d.device_get_resource(device, &all, CU_DEV_RESOURCE_TYPE_SM)))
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
                      driver().split_by_count(&share, &n_groups, &all, &rest, 0,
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
    if (!(why_not =
              failure("cuDevResourceGenerateDesc", driver().generate_desc(&share_desc, &share, 1)))
             .empty() ||
        !(why_not =
              failure("cuDevResourceGenerateDesc", driver().generate_desc(&rest_desc, &rest, 1)))
             .empty() ||
        !(why_not = failure("cuGreenCtxCreate",
                            driver().green_create(&p->m_contexts->coupling, share_desc, device,
                                                  CU_GREEN_CTX_DEFAULT_STREAM)))
             .empty() ||
        !(why_not = failure("cuGreenCtxCreate",
                            driver().green_create(&p->m_contexts->fluid, rest_desc, device,
                                                  CU_GREEN_CTX_DEFAULT_STREAM)))
             .empty())
        return nullptr;
    int lowest = 0, highest = 0;
    CAPFLOW_CUDA_CHECK(cudaDeviceGetStreamPriorityRange(&lowest, &highest));
    CUstream coupling{}, fluid{};
    if (!(why_not = failure("cuGreenCtxStreamCreate",
                            driver().green_stream_create(&coupling, p->m_contexts->coupling,
                                                         CU_STREAM_NON_BLOCKING, highest)))
             .empty())
        return nullptr;
    p->m_coupling_stream = std::make_unique<Stream>(coupling);
    if (!(why_not = failure("cuGreenCtxStreamCreate",
                            driver().green_stream_create(&fluid, p->m_contexts->fluid,
                                                         CU_STREAM_NON_BLOCKING, lowest)))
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
