#include "capflow/ibm/coupling.hpp"

#include "capflow/ibm/stencil.hpp"

#include "capflow/core/launch.hpp"

namespace capflow::ibm {

template <class Real>
void interpolate_velocity(DeltaKind kind, const LatticeGrid& grid, const Real* velocity,
                          const Vec3* x, Vec3* u, Index n_nodes, const Vec3* k, double s)
{
    const Index n = grid.n_cells();
    for_each(n_nodes, [=] CAPFLOW_HD(Index node) {
        const Vec3 p = k ? x[node] + s * k[node] : x[node];
        Vec3 sum;
        for_stencil(kind, grid, p, [&](Index cell, double w) {
            sum += w * Vec3{static_cast<double>(velocity[cell]),
                            static_cast<double>(velocity[n + cell]),
                            static_cast<double>(velocity[2 * n + cell])};
        });
        u[node] = sum;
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
                                             const Vec3*, Vec3*, Index, const Vec3*, double);      \
    template void clear_slices<Real>(const LatticeGrid&, int, int, Real*);
CAPFLOW_INSTANTIATE(float)
CAPFLOW_INSTANTIATE(double)
#undef CAPFLOW_INSTANTIATE

} // namespace capflow::ibm
