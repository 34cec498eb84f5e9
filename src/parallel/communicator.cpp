#include "capflow/parallel/communicator.hpp"

#include "capflow/core/error.hpp"

#include <cstring>
#include <string>

#if defined(CAPFLOW_USE_MPI)
#include <mpi.h>
#if defined(CAPFLOW_USE_CUDA) && __has_include(<mpi-ext.h>)
#include <mpi-ext.h> // Open MPI's MPIX_CUDA_AWARE_SUPPORT and MPIX_Query_cuda_support
#endif
#endif

namespace capflow::parallel {

#if defined(CAPFLOW_USE_MPI)

namespace {

void check(int code, const char* what)
{
    if (code != MPI_SUCCESS)
        throw Error(std::string("MPI call failed: ") + what);
}

bool mpi_running()
{
    int initialised = 0, finalised = 0;
    MPI_Initialized(&initialised);
    MPI_Finalized(&finalised);
    return initialised && !finalised;
}

static_assert(sizeof(MPI_Request) <= sizeof(long long), "MPI_Request must fit the opaque slot");

} // namespace

Communicator Communicator::world()
{
    Communicator c;
    if (mpi_running()) {
        MPI_Comm_rank(MPI_COMM_WORLD, &c.m_rank);
        MPI_Comm_size(MPI_COMM_WORLD, &c.m_size);
    }
    return c;
}

void Communicator::sum(double* values, std::size_t n) const
{
    if (m_size > 1)
        check(MPI_Allreduce(MPI_IN_PLACE, values, static_cast<int>(n), MPI_DOUBLE, MPI_SUM,
                            MPI_COMM_WORLD),
              "MPI_Allreduce(sum)");
}

void Communicator::max(double* values, std::size_t n) const
{
    if (m_size > 1)
        check(MPI_Allreduce(MPI_IN_PLACE, values, static_cast<int>(n), MPI_DOUBLE, MPI_MAX,
                            MPI_COMM_WORLD),
              "MPI_Allreduce(max)");
}

long Communicator::sum(long value) const
{
    if (m_size > 1)
        check(MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD),
              "MPI_Allreduce(long)");
    return value;
}

std::uint64_t Communicator::sum_wrapping(std::uint64_t value) const
{
    if (m_size > 1)
        check(MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD),
              "MPI_Allreduce(uint64)");
    return value;
}

void Communicator::send(const void* data, std::size_t bytes, int to, int tag) const
{
    check(MPI_Send(data, static_cast<int>(bytes), MPI_BYTE, to, tag, MPI_COMM_WORLD), "MPI_Send");
}

void Communicator::receive(void* data, std::size_t bytes, int from, int tag) const
{
    check(MPI_Recv(data, static_cast<int>(bytes), MPI_BYTE, from, tag, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE),
          "MPI_Recv");
}

std::vector<double> Communicator::all_gather(const std::vector<double>& local) const
{
    if (m_size == 1)
        return local;
    std::vector<int> counts(static_cast<std::size_t>(m_size)), offsets(counts.size());
    const int n = static_cast<int>(local.size());
    check(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD),
          "MPI_Allgather(counts)");
    int total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
        offsets[r] = total;
        total += counts[r];
    }
    std::vector<double> all(static_cast<std::size_t>(total));
    check(MPI_Allgatherv(local.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
                         MPI_DOUBLE, MPI_COMM_WORLD),
          "MPI_Allgatherv");
    return all;
}

void Communicator::broadcast(void* data, std::size_t bytes, int root) const
{
    if (m_size > 1)
        check(MPI_Bcast(data, static_cast<int>(bytes), MPI_BYTE, root, MPI_COMM_WORLD),
              "MPI_Bcast");
}

void Communicator::post_send(const void* data, std::size_t bytes, int to, int tag)
{
    MPI_Request request;
    check(MPI_Isend(data, static_cast<int>(bytes), MPI_BYTE, to, tag, MPI_COMM_WORLD, &request),
          "MPI_Isend");
    long long slot = 0;
    std::memcpy(&slot, &request, sizeof(request));
    m_requests.push_back(slot);
}

void Communicator::post_receive(void* data, std::size_t bytes, int from, int tag)
{
    MPI_Request request;
    check(MPI_Irecv(data, static_cast<int>(bytes), MPI_BYTE, from, tag, MPI_COMM_WORLD, &request),
          "MPI_Irecv");
    long long slot = 0;
    std::memcpy(&slot, &request, sizeof(request));
    m_requests.push_back(slot);
}

void Communicator::wait()
{
    std::vector<MPI_Request> requests(m_requests.size());
    for (std::size_t i = 0; i < requests.size(); ++i)
        std::memcpy(&requests[i], &m_requests[i], sizeof(MPI_Request));
    if (!requests.empty())
        check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE),
              "MPI_Waitall");
    m_requests.clear();
}

void Communicator::barrier() const
{
    if (m_size > 1)
        MPI_Barrier(MPI_COMM_WORLD);
}

bool Communicator::accepts_backend_memory()
{
#if !defined(CAPFLOW_USE_CUDA)
    return true;
#elif defined(MPIX_CUDA_AWARE_SUPPORT) && MPIX_CUDA_AWARE_SUPPORT
    // Built with CUDA support; the library in use at run time must say so too.
    return MPIX_Query_cuda_support() == 1;
#else
    return false;
#endif
}

#else

Communicator Communicator::world()
{
    return Communicator{};
}
void Communicator::sum(double*, std::size_t) const {}
void Communicator::max(double*, std::size_t) const {}
long Communicator::sum(long value) const
{
    return value;
}
std::vector<double> Communicator::all_gather(const std::vector<double>& local) const
{
    return local;
}
void Communicator::broadcast(void*, std::size_t, int) const {}
void Communicator::post_send(const void*, std::size_t, int, int)
{
    throw Error("post_send without MPI");
}
void Communicator::post_receive(void*, std::size_t, int, int)
{
    throw Error("post_receive without MPI");
}
void Communicator::wait() {}
void Communicator::barrier() const {}
bool Communicator::accepts_backend_memory()
{
#if defined(CAPFLOW_USE_CUDA)
    return false;
#else
    return true;
#endif
}

#endif

} // namespace capflow::parallel
