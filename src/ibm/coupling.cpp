#include "capflow/ibm/coupling.hpp"

#include "capflow/core/atomic.hpp"
#include "capflow/core/launch.hpp"

namespace capflow::ibm {

namespace {

CAPFLOW_HD inline int wrap(int i, int n)
{
    const int r = i % n;
    return r < 0 ? r + n : r;
}

/// Calls visit(cell, weight) for every cell of the node's stencil inside the box.
template <class Visit>
CAPFLOW_HD inline void for_stencil(DeltaKind kind, const LatticeGrid& g, const Vec3& p, Visit visit)
{
    const DeltaStencil sx = delta_stencil(kind, p.x), sy = delta_stencil(kind, p.y),
                       sz = delta_stencil(kind, p.z);
    double wx[4], wy[4], wz[4];
    for (int a = 0; a < 4; ++a) {
        wx[a] = a < sx.count ? delta_weight(kind, sx.first + a - p.x) : 0.0;
        wy[a] = a < sy.count ? delta_weight(kind, sy.first + a - p.y) : 0.0;
        wz[a] = a < sz.count ? delta_weight(kind, sz.first + a - p.z) : 0.0;
    }
    const Index n_slice = static_cast<Index>(g.nx) * g.ny;
    for (int c = 0; c < sz.count; ++c) {
        const int k = g.local_slice(sz.first + c);
        if (k < 0)
            continue;
        for (int b = 0; b < sy.count; ++b) {
            const int j = sy.first + b;
            if (j < 0 || j >= g.ny)
                continue;
            for (int a = 0; a < sx.count; ++a) {
                int i = sx.first + a;
                if (g.periodic_x)
                    i = wrap(i, g.nx);
                else if (i < 0 || i >= g.nx)
                    continue;
                visit(static_cast<Index>(k) * n_slice + static_cast<Index>(j) * g.nx + i,
                      wx[a] * wy[b] * wz[c]);
            }
        }
    }
}

} // namespace

template <class Real>
void interpolate_velocity(DeltaKind kind, const LatticeGrid& grid, const Real* velocity,
                          const Vec3* x, Vec3* u, Index n_nodes)
{
    const Index n = grid.n_cells();
    for_each(n_nodes, [=] CAPFLOW_HD(Index node) {
        Vec3 sum;
        for_stencil(kind, grid, x[node], [&](Index cell, double w) {
            sum += w * Vec3{static_cast<double>(velocity[cell]),
                            static_cast<double>(velocity[n + cell]),
                            static_cast<double>(velocity[2 * n + cell])};
        });
        u[node] = sum;
    });
}

template <class Real>
void spread_forces(DeltaKind kind, const LatticeGrid& grid, const Vec3* x, const Vec3* force,
                   Index n_nodes, Real* force_field)
{
    const Index n = grid.n_cells();
    for_each(n_nodes, [=] CAPFLOW_HD(Index node) {
        const Vec3 f = force[node];
        for_stencil(kind, grid, x[node], [&](Index cell, double w) {
            atomic_add(force_field + cell, static_cast<Real>(w * f.x));
            atomic_add(force_field + n + cell, static_cast<Real>(w * f.y));
            atomic_add(force_field + 2 * n + cell, static_cast<Real>(w * f.z));
        });
    });
}

template <class Real>
void clear_slices(const LatticeGrid& grid, int z_first, int n_z, Real* field)
{
    const Index n_slice = static_cast<Index>(grid.nx) * grid.ny;
    const Index n = grid.n_cells();
    if (n_z > grid.nz) {
        z_first = 0;
        n_z = grid.nz;
    }
    for_each(n_slice * n_z, [=] CAPFLOW_HD(Index i) {
        const int k = grid.local_slice(z_first + static_cast<int>(i / n_slice));
        if (k < 0)
            return;
        const Index cell = static_cast<Index>(k) * n_slice + i % n_slice;
        field[cell] = field[n + cell] = field[2 * n + cell] = Real(0);
    });
}

#define CAPFLOW_INSTANTIATE(Real)                                                                  \
    template void interpolate_velocity<Real>(DeltaKind, const LatticeGrid&, const Real*,           \
                                             const Vec3*, Vec3*, Index);                           \
    template void spread_forces<Real>(DeltaKind, const LatticeGrid&, const Vec3*, const Vec3*,     \
                                      Index, Real*);                                               \
    template void clear_slices<Real>(const LatticeGrid&, int, int, Real*);
CAPFLOW_INSTANTIATE(float)
CAPFLOW_INSTANTIATE(double)
#undef CAPFLOW_INSTANTIATE

} // namespace capflow::ibm
