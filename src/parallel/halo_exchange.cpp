#include "capflow/parallel/halo_exchange.hpp"

#include "capflow/core/device_memory.hpp"
#include "capflow/core/error.hpp"
#include "capflow/core/launch.hpp"
#include "capflow/lbm/d3q19.hpp"

#include <cstdlib>
#include <string>

namespace capflow::parallel {

namespace {

constexpr int tag_up = 11;   ///< a message that moves to the upper neighbour
constexpr int tag_down = 12; ///< and to the lower one

/// The velocities with c_z = dz, in ascending order (5 of them for D3Q19).
struct FaceVelocities {
    int q[5];
};

FaceVelocities face_velocities(int dz)
{
    FaceVelocities v{};
    int k = 0;
    for (int q = 0; q < lbm::n_velocities; ++q)
        if (lbm::cz(q) == dz)
            v.q[k++] = q;
    return v;
}

/// out[j * n_slice + s] = f[q_j * n + slice * n_slice + s] (or the reverse when unpacking).
template <class Real>
void pack(const Real* f, Index n, Index n_slice, Index slice, FaceVelocities v, Real* out)
{
    for_each(5 * n_slice, [=] CAPFLOW_LAMBDA(Index i) {
        const Index j = i / n_slice, s = i % n_slice;
        out[i] = f[v.q[j] * n + slice * n_slice + s];
    });
}

template <class Real>
void unpack(const Real* in, Index n, Index n_slice, Index slice, FaceVelocities v, Real* f)
{
    for_each(5 * n_slice, [=] CAPFLOW_LAMBDA(Index i) {
        const Index j = i / n_slice, s = i % n_slice;
        f[v.q[j] * n + slice * n_slice + s] = in[i];
    });
}

/// Host staging unless MPI takes backend memory; CAPFLOW_HALO_TRANSPORT overrides.
bool choose_host_staging()
{
    const char* forced = std::getenv("CAPFLOW_HALO_TRANSPORT");
    const std::string choice = forced ? forced : "";
    if (choice.empty())
        return !Communicator::accepts_backend_memory();
    if (choice == "staged")
        return true;
    if (choice == "direct") {
        if (!Communicator::accepts_backend_memory())
            throw Error("CAPFLOW_HALO_TRANSPORT=direct, but this MPI cannot send from device "
                        "memory (not CUDA-aware): unset it or use staged");
        return false;
    }
    throw Error("CAPFLOW_HALO_TRANSPORT is '" + choice + "'; allowed: staged, direct (or unset)");
}

} // namespace

template <class Real>
HaloExchange<Real>::HaloExchange(Communicator& comm, const SlabDecomposition& slabs, Index n_slice)
    : m_comm(comm), m_slabs(slabs), m_n_slice(n_slice), m_face(5 * n_slice),
      m_n_cells(n_slice * (slabs.local_count() + 2))
{
    const auto face = static_cast<std::size_t>(m_face);
    if (m_slabs.n_ranks > 1) {
        m_send_up = DeviceBuffer<Real>(face);
        m_send_down = DeviceBuffer<Real>(face);
        m_from_below = DeviceBuffer<Real>(face);
        m_from_above = DeviceBuffer<Real>(face);
        m_host_staged = choose_host_staging();
        if (m_host_staged) {
            m_host_send_up.resize(face);
            m_host_send_down.resize(face);
            m_host_from_below.resize(face);
            m_host_from_above.resize(face);
        }
    }
}

template <class Real>
void HaloExchange<Real>::start(const Real* f)
{
    if (m_slabs.n_ranks == 1)
        return; // the pull wraps at the slab's own ends (LatticeShape::ring_first)
    const Index nl = m_slabs.local_count();
    pack(f, m_n_cells, m_n_slice, nl, face_velocities(+1), m_send_up.data());
    pack(f, m_n_cells, m_n_slice, 1, face_velocities(-1), m_send_down.data());
    const std::size_t bytes = static_cast<std::size_t>(m_face) * sizeof(Real);
    if (!m_host_staged) {
        m_comm.post_receive(m_from_below.data(), bytes, m_slabs.lower(), tag_up);
        m_comm.post_receive(m_from_above.data(), bytes, m_slabs.upper(), tag_down);
        // MPI reads the face buffers outside any stream: the packing must be done.
        memory::synchronize();
        m_comm.post_send(m_send_up.data(), bytes, m_slabs.upper(), tag_up);
        m_comm.post_send(m_send_down.data(), bytes, m_slabs.lower(), tag_down);
        return;
    }
    m_comm.post_receive(m_host_from_below.data(), bytes, m_slabs.lower(), tag_up);
    m_comm.post_receive(m_host_from_above.data(), bytes, m_slabs.upper(), tag_down);
    m_send_up.copy_to_host(m_host_send_up);
    m_send_down.copy_to_host(m_host_send_down);
    m_comm.post_send(m_host_send_up.data(), bytes, m_slabs.upper(), tag_up);
    m_comm.post_send(m_host_send_down.data(), bytes, m_slabs.lower(), tag_down);
}

template <class Real>
void HaloExchange<Real>::finish(Real* f)
{
    if (m_slabs.n_ranks == 1)
        return;
    const Index nl = m_slabs.local_count();
    m_comm.wait();
    if (m_host_staged) {
        m_from_below.copy_from_host(m_host_from_below);
        m_from_above.copy_from_host(m_host_from_above);
    }
    unpack(m_from_below.data(), m_n_cells, m_n_slice, 0, face_velocities(+1), f);
    unpack(m_from_above.data(), m_n_cells, m_n_slice, nl + 1, face_velocities(-1), f);
}

template class HaloExchange<float>;
template class HaloExchange<double>;
template class HaloExchange<lbm::Fp16s>;

} // namespace capflow::parallel
