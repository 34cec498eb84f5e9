#include "capflow/ibm/coupling.hpp"

#include "capflow/ibm/stencil.hpp"

#include "capflow/core/launch.hpp"

namespace capflow::ibm {

namespace {

template <class Real>
CAPFLOW_HD inline Vec3 velocity_at(DeltaKind kind, const LatticeGrid& grid, const Real* velocity,
                                   const Vec3& p)
{
    const Index n = grid.n_cells();
    Vec3 sum;
    for_stencil(kind, grid, p, [&](Index cell, double w) {
        sum +=
            w * Vec3{static_cast<double>(velocity[cell]), static_cast<double>(velocity[n + cell]),
                     static_cast<double>(velocity[2 * n + cell])};
    });
    return sum;
}

} // namespace

template <class Real>
void interpolate_velocity(DeltaKind kind, const LatticeGrid& grid, const Real* velocity,
                          const Vec3* x, Vec3* u, Index n_nodes, const Vec3* k, double s)
{
    for_each(n_nodes, [=] CAPFLOW_LAMBDA(Index node) {
        u[node] = velocity_at(kind, grid, velocity, k ? x[node] + s * k[node] : x[node]);
    });
}

template <class Real>
void interpolate_and_advance(DeltaKind kind, const LatticeGrid& grid, const Real* velocity, Vec3* x,
                             Vec3* u, Index n_nodes, const Vec3* k1, const Vec3* k2, const Vec3* k3)
{
    for_each(n_nodes, [=] CAPFLOW_LAMBDA(Index node) {
        if (k1) {
            const Vec3 k4 = velocity_at(kind, grid, velocity, x[node] + k3[node]);
            u[node] = k4;
            x[node] += (1.0 / 6.0) * (k1[node] + 2.0 * k2[node] + 2.0 * k3[node] + k4);
        } else {
            const Vec3 v = velocity_at(kind, grid, velocity, x[node]);
            u[node] = v;
            x[node] += v;
        }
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
    for_each(n_slice * n_z, [=] CAPFLOW_LAMBDA(Index i) {
        const int k = grid.local_slice(z_first + static_cast<int>(i / n_slice));
        if (k < 0)
            return;
        const Index cell = static_cast<Index>(k) * n_slice + i % n_slice;
        field[cell] = field[n + cell] = field[2 * n + cell] = Real(0);
    });
}

#define CAPFLOW_INSTANTIATE(Real)                                                                  \
    template void interpolate_velocity<Real>(DeltaKind, const LatticeGrid&, const Real*,           \
                                             const Vec3*, Vec3*, Index, const Vec3*, double);      \
    template void interpolate_and_advance<Real>(DeltaKind, const LatticeGrid&, const Real*, Vec3*, \
                                                Vec3*, Index, const Vec3*, const Vec3*,            \
                                                const Vec3*);                                      \
    template void clear_slices<Real>(const LatticeGrid&, int, int, Real*);
CAPFLOW_INSTANTIATE(float)
CAPFLOW_INSTANTIATE(double)
#undef CAPFLOW_INSTANTIATE

} // namespace capflow::ibm
