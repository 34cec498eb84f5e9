#include "capflow/ibm/force_spreading.hpp"

#include "capflow/core/atomic.hpp"
#include "capflow/core/launch.hpp"
#include "capflow/ibm/coupling.hpp"

#include <cmath>
#include <limits>

namespace capflow::ibm {

namespace {

/// Fixed-point units per force unit for the bound B: 2^(61 - e), 2^e <= B < 2^(e+1), so
/// |contribution| <= B maps below 2^62 and a cell's sum of them stays below 2^63.
CAPFLOW_HD inline double fixed_point_scale(double bound)
{
    return bound > 0.0 && std::isfinite(bound) ? std::ldexp(1.0, 61 - std::ilogb(bound)) : 1.0;
}

/// A contribution in fixed point, as the two's-complement bits the integer adds use
/// (unsigned: wrap-around addition is defined, and the final sum fits a signed value).
CAPFLOW_HD inline unsigned long long to_fixed(double value, double scale)
{
    return static_cast<unsigned long long>(static_cast<long long>(std::llrint(value * scale)));
}

/// Adds one stencil cell's share of a node's force to the fixed-point sums of the
/// cells of `rect` in the slices z_first .. z_first + n_z - 1 (modulo nz).
struct SpreadInto {
    unsigned long long* sums;
    unsigned long long* lost;
    LatticeGrid g;
    SliceRect rect;
    Index n_slice, n_box;
    int z_first, n_z;

    CAPFLOW_HD void operator()(Index cell, double w, const Vec3& f, double scale) const
    {
        // The cell's place in the slices spread into.
        const auto c = static_cast<std::uint32_t>(cell), ns = static_cast<std::uint32_t>(n_slice);
        const std::uint32_t local = c / ns, node = c - local * ns;
        const auto nx = static_cast<std::uint32_t>(g.nx);
        const std::uint32_t y = node / nx, x = node - y * nx;
        const int global = static_cast<int>(local) - g.ghost + g.z_begin;
        const int slot = wrap(global - z_first, g.nz);
        if (slot >= n_z || !rect.contains(static_cast<int>(x), static_cast<int>(y))) {
            // A node that moved beyond the region (more than the padding in a step):
            // counted, not written outside the sums.
            atomic_add(lost, 1ULL);
            return;
        }
        const Index box = static_cast<Index>(slot) * n_slice + node;
        atomic_add(sums + box, to_fixed(w * f.x, scale));
        atomic_add(sums + n_box + box, to_fixed(w * f.y, scale));
        atomic_add(sums + 2 * n_box + box, to_fixed(w * f.z, scale));
    }
};

} // namespace

template <class Real>
ForceSpreading<Real>::ForceSpreading(DeltaKind kind, const LatticeGrid& grid, CouplingLayout layout)
    : m_kind(kind), m_layout(layout), m_grid(grid), m_bound(1),
      m_lost(std::vector<unsigned long long>{0})
{
}

template <class Real>
void ForceSpreading<Real>::spread(const Vec3* x, const Vec3* force, Index n_nodes, int z_first,
                                  int n_z, const SliceRect& rect, Real* force_field,
                                  const double* bound)
{
    const LatticeGrid g = m_grid;
    if (n_z > g.nz) {
        z_first = 0;
        n_z = g.nz;
    }
    const Index n_slice = static_cast<Index>(g.nx) * g.ny;
    const Index n_box = n_slice * n_z;
    if (m_sums.size() < static_cast<std::size_t>(3 * n_box)) {
        m_sums = DeviceBuffer<unsigned long long>(static_cast<std::size_t>(3 * n_box));
        fill(m_sums.data(), static_cast<Index>(m_sums.size()), 0ULL);
    }
    // The conversion below writes every cell of this spread's region, so the last
    // spread's region needs clearing only where they differ (most steps they do not: the
    // region moves by a cell every few steps).
    const bool same_region =
        m_last_count == n_z && wrap(m_last_first - z_first, g.nz) == 0 && m_last_rect == rect;
    if (m_last_count > 0 && !same_region)
        clear_region(g, m_last_first, m_last_count, m_last_rect, force_field);
    m_last_first = z_first;
    m_last_count = n_z;
    m_last_rect = rect;

    if (!bound) {
        reduce_into(
            n_nodes, 0.0, [=] CAPFLOW_LAMBDA(Index i) { return force_bound_term(force[i]); },
            m_bound.data());
        bound = m_bound.data();
    }
    unsigned long long* sums = m_sums.data();
    unsigned long long* lost = m_lost.data();
    const DeltaKind kind = m_kind;
    const SpreadInto add{sums, lost, g, rect, n_slice, n_box, z_first, n_z};
    if (m_layout == CouplingLayout::per_node) {
        for_each(n_nodes, [=] CAPFLOW_LAMBDA(Index node) {
            const double scale = fixed_point_scale(*bound);
            const Vec3 f = force[node];
            for_stencil(kind, g, x[node], [&](Index cell, double w) { add(cell, w, f, scale); });
        });
    } else {
        // A thread per stencil cell: the integer sums do not depend on who adds first.
        for_each(n_nodes * stencil_points, [=] CAPFLOW_LAMBDA(Index i) {
            const Index node = i / stencil_points;
            Index cell = 0;
            double w = 0.0;
            if (stencil_point(kind, g, x[node], static_cast<int>(i % stencil_points), cell, w))
                add(cell, w, force[node], fixed_point_scale(*bound));
        });
    }
    // Back to the field's precision over the region; the sums are left zero for the next
    // spread.
    const Index n = g.n_cells();
    for_each(rect.n_nodes() * n_z, [=] CAPFLOW_LAMBDA(Index i) {
        const SliceRect::Place p = rect.place(static_cast<std::uint32_t>(i), g.nx);
        const int k = g.local_slice(z_first + static_cast<int>(p.slice));
        if (k < 0)
            return;
        const Index box = static_cast<Index>(p.slice) * n_slice + p.slice_node;
        const Index cell = static_cast<Index>(k) * n_slice + p.slice_node;
        const double b = *bound;
        // A blown-up force (B not finite) reaches the fluid as NaN, where it is watched.
        const double unit = std::isfinite(b) ? 1.0 / fixed_point_scale(b)
                                             : std::numeric_limits<double>::quiet_NaN();
        for (int d = 0; d < 3; ++d) {
            unsigned long long& sum = sums[d * n_box + box];
            force_field[d * n + cell] =
                static_cast<Real>(static_cast<double>(static_cast<long long>(sum)) * unit);
            sum = 0;
        }
    });
}

template <class Real>
unsigned long long ForceSpreading<Real>::lost_contributions() const
{
    return m_lost.to_host()[0];
}

template class ForceSpreading<float>;
template class ForceSpreading<double>;

} // namespace capflow::ibm
