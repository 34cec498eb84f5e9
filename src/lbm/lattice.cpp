#include "capflow/lbm/lattice.hpp"

#include "capflow/core/error.hpp"
#include "capflow/core/launch.hpp"
#include "capflow/lbm/d3q19.hpp"

#include <algorithm>
#include <type_traits>

namespace capflow::lbm {

namespace {

template <class Real>
std::vector<Real> wall_terms(const SliceBoundary& b)
{
    // 6 w_q c_q.u_w per link, in the order of the link arrays (q ascending per node).
    std::vector<Real> terms;
    terms.reserve(b.fraction.size());
    for (std::size_t s = 0; s < b.kind.size(); ++s)
        for (int q = 1; q < n_velocities; ++q)
            if ((b.link_mask[s] >> q) & 1u) {
                const std::size_t link = terms.size();
                terms.push_back(
                    static_cast<Real>(6.0 * weight(q) * cz(q) * b.wall_velocity_z[link]));
            }
    return terms;
}

/// The fluid nodes (kind != 0) of the cross-section and the solid ones that fill sectors
/// (fill != 0), packed x | y << 16.
std::vector<std::uint32_t> packed_launched_nodes(const LatticeShape& shape, const SliceBoundary& b,
                                                 const std::vector<std::uint16_t>& fill)
{
    if (shape.nx > 0xffff || shape.ny > 0xffff)
        throw Error("the lattice cross-section is " + std::to_string(shape.nx) + " x " +
                    std::to_string(shape.ny) + " cells, at most 65535 a side are allowed");
    std::vector<std::uint32_t> nodes;
    for (Index y = 0; y < shape.ny; ++y)
        for (Index x = 0; x < shape.nx; ++x)
            if (const auto s = static_cast<std::size_t>(x + shape.nx * y);
                b.kind[s] != 0 || fill[s] != 0)
                nodes.push_back(static_cast<std::uint32_t>(x | (y << 16)));
    return nodes;
}

/// Per cut link of the slice (nodes ascending, q ascending in a node: the order of the
/// link arrays) its node and its velocity q | (cx + 1) << 5 | (cy + 1) << 7 | (cz + 1) << 9.
/// And the links in the pass's order, q by q, nodes ascending within one q: neighbouring
/// threads read one population at nearby cells.
struct LinkTables {
    std::vector<std::uint32_t> node, velocity, pass_order;
};

LinkTables link_tables(const SliceBoundary& b)
{
    LinkTables t;
    std::vector<std::vector<std::uint32_t>> by_velocity(n_velocities);
    for (std::size_t s = 0; s < b.kind.size(); ++s)
        for (int q = 1; q < n_velocities; ++q)
            if ((b.link_mask[s] >> q) & 1u) {
                by_velocity[static_cast<std::size_t>(q)].push_back(
                    static_cast<std::uint32_t>(t.node.size()));
                t.node.push_back(static_cast<std::uint32_t>(s));
                t.velocity.push_back(static_cast<std::uint32_t>(
                    q | (cx(q) + 1) << 5 | (cy(q) + 1) << 7 | (cz(q) + 1) << 9));
            }
    for (const std::vector<std::uint32_t>& links : by_velocity)
        t.pass_order.insert(t.pass_order.end(), links.begin(), links.end());
    return t;
}

/// Per slice node, the sectors it fills (LatticeView::sector_fill): bit p set where the
/// node is solid and, with the slice's first cell p populations past a sector's start,
/// its sector holds a fluid node. A sector that runs past the slice's ends holds nodes of
/// the slice before or after it, whose kinds are the same (the channel is z-invariant).
std::vector<std::uint16_t> sector_fill_masks(const SliceBoundary& b, std::uint32_t per_sector)
{
    const auto n_slice = static_cast<std::int64_t>(b.kind.size());
    std::vector<std::uint16_t> fill(b.kind.size(), 0);
    for (std::int64_t node = 0; node < n_slice; ++node) {
        if (b.kind[static_cast<std::size_t>(node)] != 0)
            continue;
        for (std::uint32_t phase = 0; phase < per_sector; ++phase) {
            const std::int64_t first = node - (node + phase) % per_sector;
            for (std::int64_t k = 0; k < per_sector; ++k) {
                const std::int64_t other = ((first + k) % n_slice + n_slice) % n_slice;
                if (b.kind[static_cast<std::size_t>(other)] != 0)
                    fill[static_cast<std::size_t>(node)] |= static_cast<std::uint16_t>(1u << phase);
            }
        }
    }
    return fill;
}

/// The sparse storage's tables (PopulationStorage::sparse): per row the run from its
/// first to its last fluid node (a periodic channel's rows whole, so that the box's wrap
/// in x holds), the runs one after the other.
struct SparseRows {
    std::vector<std::int32_t> row_start; ///< ny + 2: row y at y + 1 (LatticeView::row_start)
    std::vector<std::int32_t> node_slot; ///< per slice node its stored cell, -1: none
    std::vector<std::uint32_t> nodes;    ///< per stored cell of a slice, x | y << 16
};

/// The records of a slice's stored cells (StoredNode): each one's place and its node's
/// cut links, taken by node_links() from the host's tables.
std::vector<StoredNode> stored_nodes(const LatticeShape& shape, const SliceBoundary& b,
                                     const SparseRows& rows)
{
    LatticeView<float> tables;
    tables.shape = shape;
    tables.kind = b.kind.data();
    tables.link_mask = b.link_mask.data();
    tables.row_start = rows.row_start.data();
    std::vector<StoredNode> records;
    records.reserve(rows.nodes.size());
    for (const std::uint32_t place : rows.nodes) {
        const Index x = place & 0xffffu, y = place >> 16;
        records.push_back({place, node_links(tables, CellPlace{x, y, 0, x + shape.nx * y}).mask});
    }
    return records;
}

SparseRows sparse_rows(const LatticeShape& shape, const SliceBoundary& b)
{
    SparseRows rows;
    rows.row_start.assign(static_cast<std::size_t>(shape.ny + 2), 0);
    rows.node_slot.assign(static_cast<std::size_t>(shape.n_slice()), -1);
    std::int32_t stored = 0;
    for (Index y = 0; y < shape.ny; ++y) {
        Index first = shape.nx, last = -1;
        for (Index x = 0; x < shape.nx; ++x)
            if (b.kind[static_cast<std::size_t>(x + shape.nx * y)] != 0) {
                first = std::min(first, x);
                last = x;
            }
        if (last >= 0 && shape.periodic_x) {
            first = 0;
            last = shape.nx - 1;
        }
        // A row without fluid is never a neighbour's source; its start is only read for
        // the difference of two starts, which no held cell then uses.
        rows.row_start[static_cast<std::size_t>(y + 1)] =
            stored - static_cast<std::int32_t>(last >= 0 ? first : 0);
        for (Index x = first; x <= last; ++x) {
            rows.node_slot[static_cast<std::size_t>(x + shape.nx * y)] = stored++;
            rows.nodes.push_back(static_cast<std::uint32_t>(x | (y << 16)));
        }
    }
    rows.row_start.front() = rows.row_start[1];
    rows.row_start.back() = rows.row_start[static_cast<std::size_t>(shape.ny)];
    return rows;
}

template <class Real>
std::vector<Real> to_real(const std::vector<double>& values)
{
    return std::vector<Real>(values.begin(), values.end());
}

} // namespace

template <class Real>
Lattice<Real>::Lattice(const LatticeShape& shape, const SliceBoundary& boundary,
                       bool with_force_field, PopulationStorage storage, PopulationFormat format)
    : m_shape(shape), m_storage(storage), m_format(format), m_kind(boundary.kind),
      m_link_mask(boundary.link_mask), m_link_offset(boundary.link_offset),
      m_link_fraction(to_real<Real>(boundary.fraction)),
      m_link_wall_term(wall_terms<Real>(boundary))
{
    if (static_cast<Index>(boundary.kind.size()) != shape.n_slice())
        throw Error("Lattice: slice boundary data does not match the lattice shape");
    if (format == PopulationFormat::fp16s && !std::is_same_v<Real, float>)
        throw Error("Lattice: the fp16s population format stores fp32 arithmetic's populations");
    // The kernels locate cells with 32-bit arithmetic (kernels/stream.hpp).
    if (shape.n_cells() >= (Index{1} << 32))
        throw Error("the lattice has " + std::to_string(shape.n_cells()) +
                    " cells on one rank, at most 2^32 - 1 are allowed: lower "
                    "channel.cells_per_a0, channel.radius_over_a0 or channel.length_over_a0, "
                    "or run on more ranks");
    // The sparse storage shares no sector with a solid cell outside its runs: it fills
    // none (a solid node inside a run, of a channel that is not convex, is left as it is).
    const std::vector<std::uint16_t> sector_fill =
        storage == PopulationStorage::sparse
            ? std::vector<std::uint16_t>(boundary.kind.size(), 0)
            : sector_fill_masks(boundary, populations_per_sector());
    m_sector_fill = DeviceBuffer<std::uint16_t>(sector_fill);
    if (storage == PopulationStorage::sparse) {
        SparseRows rows = sparse_rows(shape, boundary);
        m_stored_per_slice = static_cast<Index>(rows.nodes.size());
        m_node_slot = std::move(rows.node_slot);
        m_row_start = DeviceBuffer<std::int32_t>(rows.row_start);
        m_stored_nodes = DeviceBuffer<StoredNode>(stored_nodes(shape, boundary, rows));
    } else {
        m_stored_per_slice = shape.n_slice();
    }
    m_launched_nodes =
        DeviceBuffer<std::uint32_t>(packed_launched_nodes(shape, boundary, sector_fill));
    const LinkTables links = link_tables(boundary);
    if (links.node.size() != m_link_wall_term.size())
        throw Error("Lattice: the link mask does not match the link arrays");
    m_link_node = DeviceBuffer<std::uint32_t>(links.node);
    m_link_velocity = DeviceBuffer<std::uint32_t>(links.velocity);
    m_link_pass_order = DeviceBuffer<std::uint32_t>(links.pass_order);
    m_wall_incoming = DeviceBuffer<Real>(links.node.size() * static_cast<std::size_t>(shape.nz));
    const auto n = static_cast<std::size_t>(shape.n_cells());
    const auto n_held = static_cast<std::size_t>(n_stored());
    for (int k = 0; k < 2; ++k) {
        if (format == PopulationFormat::fp16s)
            m_f16[k] = DeviceBuffer<Fp16s>(n_velocities * n_held);
        else
            m_f[k] = DeviceBuffer<Real>(n_velocities * n_held);
    }
    if (with_force_field) {
        m_force = DeviceBuffer<Real>(3 * n);
        fill(m_force.data(), static_cast<Index>(3 * n), Real(0));
    }
}

template <class Real>
LatticeView<Real> Lattice<Real>::view(WallRuleKind rule) const
{
    LatticeView<Real> v;
    v.shape = m_shape;
    v.n_stored = n_stored();
    if (m_storage == PopulationStorage::sparse) {
        v.row_start = m_row_start.data();
        v.stored_per_slice = m_stored_per_slice;
    }
    v.kind = m_kind.data();
    v.link_mask = m_link_mask.data();
    v.link_offset = m_link_offset.data();
    v.link_fraction = m_link_fraction.data();
    v.link_wall_term = m_link_wall_term.data();
    v.wall_rule = rule;
    v.links_per_slice = links_per_slice();
    v.link_node = m_link_node.data();
    v.link_velocity = m_link_velocity.data();
    v.wall_incoming = m_wall_incoming.data();
    // n_cells < 2^32 (the constructor checks).
    const std::uint32_t per_sector = populations_per_sector();
    v.sector_fill = m_sector_fill.data();
    v.cells_phase = static_cast<std::uint32_t>(m_shape.n_cells()) % per_sector;
    v.slice_phase = static_cast<std::uint32_t>(m_shape.n_slice()) % per_sector;
    for (int q : {0, 1, 7}) // one velocity of each weight class
        v.population_shift[q == 0 ? 0 : q == 1 ? 1 : 2] = population_shift(q);
    return v;
}

template <class Real>
template <class F>
void Lattice<Real>::for_each_held_population(F f) const
{
    const auto n = static_cast<std::size_t>(n_cells()),
               n_held = static_cast<std::size_t>(n_stored());
    const auto n_slice = static_cast<std::size_t>(m_shape.n_slice());
    const auto per_slice = static_cast<std::size_t>(m_stored_per_slice);
    for (std::size_t q = 0; q < n_velocities; ++q)
        for (std::size_t z = 0; z < static_cast<std::size_t>(m_shape.nz); ++z)
            for (std::size_t node = 0; node < n_slice; ++node)
                if (const std::int32_t slot = m_node_slot[node]; slot >= 0)
                    f(q * n + z * n_slice + node,
                      q * n_held + z * per_slice + static_cast<std::size_t>(slot));
}

template <class Real>
std::vector<Real> Lattice<Real>::stored_to_host() const
{
    if (m_format == PopulationFormat::full)
        return m_f[m_current].to_host();
    const std::vector<Fp16s> stored = m_f16[m_current].to_host();
    std::vector<Real> values(stored.size());
    for (std::size_t i = 0; i < stored.size(); ++i)
        values[i] = population_value<float>(stored[i]);
    return values;
}

template <class Real>
std::vector<Real> Lattice<Real>::populations_to_host() const
{
    std::vector<Real> stored = stored_to_host();
    if (m_storage == PopulationStorage::box)
        return stored;
    std::vector<Real> box(n_velocities * static_cast<std::size_t>(n_cells()), Real(0));
    for_each_held_population(
        [&](std::size_t in_box, std::size_t in_store) { box[in_box] = stored[in_store]; });
    return box;
}

template <class Real>
void Lattice<Real>::load_populations(const std::vector<Real>& host)
{
    m_density_shift = 0.0;
    if (host.size() != n_velocities * static_cast<std::size_t>(n_cells()))
        throw Error("Lattice: the populations to load do not match the box");
    std::vector<Real> stored;
    if (m_storage == PopulationStorage::box) {
        stored = host;
    } else {
        stored.assign(n_velocities * static_cast<std::size_t>(n_stored()), Real(0));
        for_each_held_population(
            [&](std::size_t in_box, std::size_t in_store) { stored[in_store] = host[in_box]; });
    }
    if (m_format == PopulationFormat::full) {
        m_f[m_current].copy_from_host(stored);
        return;
    }
    // A value read from an fp16s store converts back to the same bits (binary16 values are
    // exact in fp32), so a restart of an fp16s run continues it bitwise.
    std::vector<Fp16s> encoded(stored.size());
    for (std::size_t i = 0; i < stored.size(); ++i)
        encoded[i] = stored_population<Fp16s>(static_cast<float>(stored[i]));
    m_f16[m_current].copy_from_host(encoded);
}

template class Lattice<float>;
template class Lattice<double>;

} // namespace capflow::lbm
