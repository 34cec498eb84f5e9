#pragma once
/// The ranks of a run: a thin layer over MPI_COMM_WORLD that the physics layers call
/// for reductions and exchanges. Without MPI (or on one rank) every call is local, so
/// the same code serves 1 and N ranks. Buffers are host memory unless
/// accepts_backend_memory() says MPI can read and write the backend's memory itself
/// (always with the CPU backend; with CUDA only for a CUDA-aware MPI, which the GPU
/// machine's Open MPI is not): otherwise callers stage device data through the host.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace capflow::parallel {

class Communicator {
public:
    /// MPI_COMM_WORLD when MPI is initialised; otherwise a single rank.
    static Communicator world();
    /// This rank alone, even inside an MPI run (reference runs in tests).
    static Communicator self() { return Communicator{}; }

    int rank() const { return m_rank; }
    int size() const { return m_size; }
    bool is_root() const { return m_rank == 0; }

    /// In-place element-wise sums and maxima over all ranks.
    void sum(double* values, std::size_t n) const;
    void max(double* values, std::size_t n) const;
    double sum(double value) const
    {
        sum(&value, 1);
        return value;
    }
    double max(double value) const
    {
        max(&value, 1);
        return value;
    }
    long sum(long value) const;
    /// Sum modulo 2^64 (checksums).
    std::uint64_t sum_wrapping(std::uint64_t value) const;
    /// Blocking point-to-point transfer of bytes.
    void send(const void* data, std::size_t bytes, int to, int tag) const;
    void receive(void* data, std::size_t bytes, int from, int tag) const;
    /// Every rank's `local` values, concatenated in rank order, on every rank.
    std::vector<double> all_gather(const std::vector<double>& local) const;
    /// Broadcast n bytes from `root`.
    void broadcast(void* data, std::size_t bytes, int root) const;
    /// Posts a non-blocking send and receive (tags distinguish the two z-directions);
    /// wait() completes every posted request.
    void post_send(const void* data, std::size_t bytes, int to, int tag);
    void post_receive(void* data, std::size_t bytes, int from, int tag);
    void wait();
    void barrier() const;
    /// Whether MPI takes pointers to backend memory (DeviceBuffer data): the CPU backend,
    /// or a CUDA-aware MPI that says so at run time (MPIX_Query_cuda_support).
    static bool accepts_backend_memory();

private:
    int m_rank = 0, m_size = 1;
    std::vector<long long> m_requests; ///< MPI_Request handles, opaque here
};

} // namespace capflow::parallel
