#pragma once
/// Exchange of the populations that cross the z-faces of a rank's slab (the five
/// D3Q19 velocities with c_z = +1 through the upper face, the five with c_z = -1
/// through the lower one) into the neighbours' ghost slices. With one rank there is
/// nothing to exchange: the slab is its own neighbour across the periodic ends, and the
/// pull wraps there itself (LatticeShape::ring_first). Split into start (pack, stage to the
/// host, post the messages) and finish (wait, unpack), so the interior of the slab can
/// be computed while the faces travel.
///
/// Transport: MPI reads and writes the device face buffers directly where it accepts
/// backend memory (the CPU backend; a CUDA-aware MPI), else they are staged through
/// host copies. CAPFLOW_HALO_TRANSPORT = staged | direct in the environment forces one
/// (direct where MPI cannot take device pointers is an error).
///
/// Local layout: slice 0 and slice nl + 1 are ghosts, 1 .. nl the slab.

#include "capflow/core/config.hpp"
#include "capflow/core/device_buffer.hpp"
#include "capflow/lbm/kernels/population_format.hpp"
#include "capflow/parallel/communicator.hpp"
#include "capflow/parallel/decomposition.hpp"

#include <vector>

namespace capflow::parallel {

using capflow::Index;

/// Real: the type of the populations as stored (a float type, or lbm::Fp16s).
template <class Real>
class HaloExchange {
public:
    using Element = Real;

    /// n_slice: the cells a slice of the populations holds (the box's cross-section, or the
    /// sparse storage's runs), slices contiguous in each population's array.
    HaloExchange(Communicator& comm, const SlabDecomposition& slabs, Index n_slice);

    void start(const Real* f);
    void finish(Real* f);
    /// Bytes this rank sends per exchange (both faces).
    double bytes_sent() const { return 2.0 * static_cast<double>(m_face) * sizeof(Real); }
    /// True when the faces go through host copies.
    bool host_staged() const { return m_host_staged; }

private:
    Communicator& m_comm;
    SlabDecomposition m_slabs;
    Index m_n_slice, m_face, m_n_cells;
    bool m_host_staged = false;
    DeviceBuffer<Real> m_send_up, m_send_down, m_from_below, m_from_above;
    std::vector<Real> m_host_send_up, m_host_send_down, m_host_from_below, m_host_from_above;
};

extern template class HaloExchange<float>;
extern template class HaloExchange<double>;
extern template class HaloExchange<lbm::Fp16s>;

} // namespace capflow::parallel
