#pragma once
/// The lattice state of one rank: two population buffers (pull scheme), the wall
/// data of one cross-section, and the optional per-cell force field.

#include "capflow/core/device_buffer.hpp"
#include "capflow/lbm/kernels/stream.hpp"

#include <cstdint>
#include <vector>

namespace capflow::lbm {

/// Host description of the cut links of one slice (filled by the geometry layer).
struct SliceBoundary {
    std::vector<std::uint8_t> kind;
    std::vector<std::uint32_t> link_mask;
    std::vector<std::int32_t> link_offset;
    std::vector<double> fraction;
    std::vector<double> wall_velocity_z;
};

/// Which threads the fused step launches: one per cell of the box, the solid ones
/// returning after reading their kind, or one per fluid cell, from the list of the
/// cross-section's fluid nodes (the tube's box is 21 % solid).
enum class CellLaunch { box, fluid_cells };

template <class Real>
class Lattice {
public:
    Lattice(const LatticeShape& shape, const SliceBoundary& boundary, bool with_force_field);

    const LatticeShape& shape() const { return m_shape; }
    Index n_cells() const { return m_shape.n_cells(); }
    LatticeView<Real> view(WallRuleKind rule) const;

    /// Post-collision populations of the last completed step.
    const Real* populations() const { return m_f[m_current].data(); }
    Real* populations() { return m_f[m_current].data(); }
    Real* next_populations() { return m_f[1 - m_current].data(); }
    void swap() { m_current = 1 - m_current; }

    bool has_force_field() const { return !m_force.empty(); }
    CellLaunch cell_launch() const { return m_cell_launch; }
    void set_cell_launch(CellLaunch launch) { m_cell_launch = launch; }
    /// The fluid nodes of the cross-section in ascending order, packed x | y << 16.
    const std::uint32_t* fluid_slice_nodes() const { return m_fluid_nodes.data(); }
    Index n_fluid_slice_nodes() const { return static_cast<Index>(m_fluid_nodes.size()); }
    /// Force density field, three SoA components (x, y, z) of n_cells each.
    Real* force_field() { return m_force.data(); }
    const Real* force_field() const { return m_force.data(); }

    /// Populations of every cell to host memory (checks and I/O only).
    std::vector<Real> populations_to_host() const { return m_f[m_current].to_host(); }
    /// Sets the current populations of every cell (a restart).
    void load_populations(const std::vector<Real>& host) { m_f[m_current].copy_from_host(host); }

private:
    LatticeShape m_shape;
    DeviceBuffer<Real> m_f[2];
    int m_current = 0;
    DeviceBuffer<std::uint8_t> m_kind;
    DeviceBuffer<std::uint32_t> m_link_mask;
    DeviceBuffer<std::int32_t> m_link_offset;
    DeviceBuffer<Real> m_link_fraction;
    DeviceBuffer<Real> m_link_wall_term;
    DeviceBuffer<Real> m_force;
    DeviceBuffer<std::uint32_t> m_fluid_nodes;
    CellLaunch m_cell_launch = CellLaunch::box;
};

extern template class Lattice<float>;
extern template class Lattice<double>;

} // namespace capflow::lbm
