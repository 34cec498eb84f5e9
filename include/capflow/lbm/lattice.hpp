#pragma once
/// The lattice state of one rank: two population buffers (pull scheme), the wall
/// data of one cross-section, and the optional per-cell force field.

#include "capflow/core/device_buffer.hpp"
#include "capflow/lbm/d3q19.hpp"
#include "capflow/lbm/kernels/stream.hpp"

#include <cstdint>
#include <type_traits>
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
/// returning after reading their kind (or filling a sector), in rows (a warp: 32 cells of
/// a row) or in tiles of the cross-section (a warp: 16 x 2 or 8 x 4 cells); or one per
/// fluid cell, from a list of the cross-section's fluid nodes and the solid ones that fill
/// sectors (the tube's box is 21 % solid). Tiles put fewer warps across the wall (on the
/// paper's 80 x 80 section a row of 2.5 warps crosses it twice) and leave whole warps
/// solid, which return at once; a row of a tile is 64 or 32 bytes in fp32, still whole
/// sectors.
enum class CellLaunch { box, tiles_16x2, tiles_8x4, fluid_cells };

/// Where the fused step's wall rules run: in its pull, per boundary cell (fused), or in a
/// pass over the cut links just before it (separate), whose results the step reads in
/// place of the reflected populations, so that its warps never diverge. Both give the
/// same populations bitwise.
enum class WallStage { fused, separate };

template <class Real>
class Lattice {
public:
    /// format fp16s needs Real = float (population_format.hpp).
    Lattice(const LatticeShape& shape, const SliceBoundary& boundary, bool with_force_field,
            PopulationStorage storage = PopulationStorage::box,
            PopulationFormat format = PopulationFormat::full);

    const LatticeShape& shape() const { return m_shape; }
    /// Cells of the box: the size of the force field and of every moment field.
    Index n_cells() const { return m_shape.n_cells(); }
    PopulationStorage storage() const { return m_storage; }
    PopulationFormat format() const { return m_format; }
    /// Stored populations in a 32-byte sector (sector_populations).
    std::uint32_t populations_per_sector() const
    {
        return static_cast<std::uint32_t>(32 / population_bytes());
    }
    /// Bytes of one stored population.
    std::size_t population_bytes() const
    {
        return m_format == PopulationFormat::fp16s ? sizeof(Fp16s) : sizeof(Real);
    }
    /// Cells that hold populations, per slice and in all (the populations' stride).
    Index stored_per_slice() const { return m_stored_per_slice; }
    Index n_stored() const { return m_stored_per_slice * m_shape.nz; }
    LatticeView<Real> view(WallRuleKind rule) const;

    /// Post-collision populations of the last completed step, in the format full (null in
    /// fp16s: use populations_as).
    const Real* populations() const { return m_f[m_current].data(); }
    Real* populations() { return m_f[m_current].data(); }
    Real* next_populations() { return m_f[1 - m_current].data(); }
    /// The same as the stored type: Real (format full) or Fp16s (format fp16s); null for the
    /// other type.
    template <class Stored>
    const Stored* populations_as() const
    {
        return stored_buffers<Stored>()[m_current].data();
    }
    template <class Stored>
    Stored* populations_as()
    {
        return stored_buffers<Stored>()[m_current].data();
    }
    template <class Stored>
    Stored* next_populations_as()
    {
        return stored_buffers<Stored>()[1 - m_current].data();
    }
    /// The step's output becomes the current populations; they hold any pending shift.
    void swap()
    {
        m_current = 1 - m_current;
        m_density_shift = 0.0;
    }
    /// Adds delta to rho in every fluid cell at no change of velocity (f_q += w_q delta),
    /// without a pass over the lattice: every read through view() adds it until the next
    /// swap, so the next fused step writes it into its output. Folded this way, the mass
    /// correction of a Bouzidi wall costs no bytes of its own.
    void shift_density(double delta) { m_density_shift += delta; }
    /// The pending shift of rho, read by the checks and I/O that take the stored values.
    double density_shift() const { return m_density_shift; }
    /// w_q delta as the populations' type, per weight class (rest, axis, diagonal).
    Real population_shift(int q) const { return static_cast<Real>(weight(q) * m_density_shift); }

    bool has_force_field() const { return !m_force.empty(); }
    CellLaunch cell_launch() const { return m_cell_launch; }
    void set_cell_launch(CellLaunch launch) { m_cell_launch = launch; }
    WallStage wall_stage() const { return m_wall_stage; }
    void set_wall_stage(WallStage stage) { m_wall_stage = stage; }
    /// Cut links of one slice (the same in every slice).
    Index links_per_slice() const { return static_cast<Index>(m_link_node.size()); }
    /// Per cut link of the box, slice after slice: what it brings in (the wall pass).
    Real* wall_incoming() { return m_wall_incoming.data(); }
    /// The links of a slice in the order the wall pass takes them: q by q.
    const std::uint32_t* link_pass_order() const { return m_link_pass_order.data(); }
    /// The nodes of the cross-section that the launch over fluid cells runs, ascending,
    /// packed x | y << 16: the fluid nodes and the solid ones that fill sectors.
    const std::uint32_t* launched_slice_nodes() const { return m_launched_nodes.data(); }
    Index n_launched_slice_nodes() const { return static_cast<Index>(m_launched_nodes.size()); }
    /// The sparse storage's cells of a slice in their order: place and links.
    const StoredNode* stored_slice_nodes() const { return m_stored_nodes.data(); }
    /// Force density field, three SoA components (x, y, z) of n_cells each.
    Real* force_field() { return m_force.data(); }
    const Real* force_field() const { return m_force.data(); }

    /// Populations of every cell of the box to host memory, q * n_cells() + cell, whatever
    /// the storage (checks and I/O only); cells the sparse storage does not hold read 0.
    std::vector<Real> populations_to_host() const;
    /// Sets the current populations from the box layout of populations_to_host() (a
    /// restart).
    void load_populations(const std::vector<Real>& host);

private:
    /// f(index in the box layout, index in the store) for every population the sparse
    /// storage holds (host).
    template <class F>
    void for_each_held_population(F f) const;
    template <class Stored>
    auto& stored_buffers()
    {
        if constexpr (std::is_same_v<Stored, Fp16s>)
            return m_f16;
        else
            return m_f;
    }
    template <class Stored>
    const auto& stored_buffers() const
    {
        return const_cast<Lattice*>(this)->stored_buffers<Stored>();
    }
    /// The current populations as Real, in the store's order (host).
    std::vector<Real> stored_to_host() const;

    LatticeShape m_shape;
    PopulationStorage m_storage;
    PopulationFormat m_format;
    /// Per slice node its cell among a slice's stored ones, -1 where none (host).
    std::vector<std::int32_t> m_node_slot;
    Index m_stored_per_slice = 0;
    DeviceBuffer<std::int32_t> m_row_start;
    DeviceBuffer<StoredNode> m_stored_nodes;
    DeviceBuffer<Real> m_f[2];    ///< format full
    DeviceBuffer<Fp16s> m_f16[2]; ///< format fp16s
    int m_current = 0;
    DeviceBuffer<std::uint8_t> m_kind;
    DeviceBuffer<std::uint32_t> m_link_mask;
    DeviceBuffer<std::int32_t> m_link_offset;
    DeviceBuffer<Real> m_link_fraction;
    DeviceBuffer<Real> m_link_wall_term;
    DeviceBuffer<Real> m_force;
    DeviceBuffer<std::uint32_t> m_launched_nodes;
    DeviceBuffer<std::uint32_t> m_link_node;
    DeviceBuffer<std::uint32_t> m_link_velocity;
    DeviceBuffer<std::uint32_t> m_link_pass_order;
    DeviceBuffer<Real> m_wall_incoming;
    DeviceBuffer<std::uint16_t> m_sector_fill;
    CellLaunch m_cell_launch = CellLaunch::box;
    WallStage m_wall_stage = WallStage::fused;
    double m_density_shift = 0.0;
};

extern template class Lattice<float>;
extern template class Lattice<double>;

} // namespace capflow::lbm
