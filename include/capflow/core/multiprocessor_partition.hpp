#pragma once
/// A split of the GPU's multiprocessors between two streams that run side by side: a few
/// for a chain of short, dependent, latency-bound kernels (the capsule's coupling), the
/// rest for a long bandwidth-bound kernel (the fluid slices the capsule does not force).
/// Shared, the chain's blocks wait for multiprocessors that the long kernel's blocks hold
/// and run beside them, so the chain takes longer beside the fluid than alone; split, each
/// keeps its own multiprocessors (memory bandwidth and the L2 cache stay shared).
///
/// Built on CUDA green contexts (driver API, CUDA 12.4 and later). Where there are none
/// (the CPU backend, or a driver or sandbox that refuses them), make() returns nothing
/// and says why: the caller runs the two streams on shared multiprocessors instead.

#include "capflow/core/stream.hpp"

#include <memory>
#include <string>

namespace capflow {

class MultiprocessorPartition {
public:
    /// The chain gets at least `coupling_multiprocessors` (rounded up to the device's
    /// granularity), the fluid the rest. Null, with the reason in `why_not`, where the
    /// split cannot be made or its streams do not run a kernel on their own share.
    static std::unique_ptr<MultiprocessorPartition> make(int coupling_multiprocessors,
                                                         std::string& why_not);
    /// The most multiprocessors the chain may ask for on this device (all but the least
    /// share the split leaves the fluid); 0 where no split can be made.
    static int most_for_coupling();
    ~MultiprocessorPartition();
    MultiprocessorPartition(const MultiprocessorPartition&) = delete;
    MultiprocessorPartition& operator=(const MultiprocessorPartition&) = delete;

    /// High priority, on the chain's multiprocessors.
    const Stream& coupling_stream() const { return *m_coupling_stream; }
    /// On the rest.
    const Stream& fluid_stream() const { return *m_fluid_stream; }
    int coupling_multiprocessors() const { return m_coupling_count; }
    int fluid_multiprocessors() const { return m_fluid_count; }
    /// Distinct multiprocessors a wide probe kernel ran on in each stream (at most the
    /// counts above: the split holds).
    int coupling_multiprocessors_seen() const { return m_coupling_seen; }
    int fluid_multiprocessors_seen() const { return m_fluid_seen; }

private:
    MultiprocessorPartition() = default;
    struct Contexts;
    std::unique_ptr<Contexts> m_contexts; ///< outlives the streams (declared first)
    std::unique_ptr<Stream> m_coupling_stream, m_fluid_stream;
    int m_coupling_count = 0, m_fluid_count = 0;
    int m_coupling_seen = 0, m_fluid_seen = 0;
};

} // namespace capflow
