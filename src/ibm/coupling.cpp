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

/// One lane's part of velocity_at: the stencil cells lane, lane + group_lanes, ...
template <class Real>
CAPFLOW_HD inline Vec3 velocity_part(DeltaKind kind, const LatticeGrid& grid, const Real* velocity,
                                     const Vec3& p, int lane)
{
    const Index n = grid.n_cells();
    Vec3 sum;
    for (int point = lane; point < stencil_points; point += group_lanes) {
        Index cell = 0;
        double w = 0.0;
        if (stencil_point(kind, grid, p, point, cell, w))
            sum += w * Vec3{static_cast<double>(velocity[cell]),
                            static_cast<double>(velocity[n + cell]),
                            static_cast<double>(velocity[2 * n + cell])};
    }
    return sum;
}

/// finish(node, u) with u the velocity interpolated at position(node), in the layout.
template <class Real, class Position, class Finish>
void interpolate_each(CouplingLayout layout, DeltaKind kind, const LatticeGrid& grid,
                      const Real* velocity, Index n_nodes, Position position, Finish finish)
{
    if (layout == CouplingLayout::per_node) {
        for_each(n_nodes, [=] CAPFLOW_LAMBDA(Index node) {
            finish(node, velocity_at(kind, grid, velocity, position(node)));
        });
        return;
    }
    for_each_group_sum<Vec3>(
        n_nodes,
        [=] CAPFLOW_LAMBDA(Index node, int lane) {
            return velocity_part(kind, grid, velocity, position(node), lane);
        },
        finish);
}

} // namespace

template <class Real>
void interpolate_velocity(DeltaKind kind, const LatticeGrid& grid, const Real* velocity,
                          const Vec3* x, Vec3* u, Index n_nodes, const Vec3* k, double s,
                          CouplingLayout layout)
{
    interpolate_each(
        layout, kind, grid, velocity, n_nodes,
        [=] CAPFLOW_LAMBDA(Index node) { return k ? x[node] + s * k[node] : x[node]; },
        [=] CAPFLOW_LAMBDA(Index node, const Vec3& v) { u[node] = v; });
}

template <class Real>
void interpolate_and_advance(DeltaKind kind, const LatticeGrid& grid, const Real* velocity, Vec3* x,
                             Vec3* u, Index n_nodes, CouplingLayout layout)
{
    // All lanes of a node read x[node] before their group's sum and lane 0 writes it
    // after: the position moves only once its whole stencil has been read.
    interpolate_each(
        layout, kind, grid, velocity, n_nodes, [=] CAPFLOW_LAMBDA(Index node) { return x[node]; },
        [=] CAPFLOW_LAMBDA(Index node, const Vec3& v) {
            u[node] = v;
            x[node] += v;
        });
}

template <class Real>
void interpolate_rk4_and_advance(DeltaKind kind, const LatticeGrid& grid, const Real* velocity,
                                 Vec3* x, Vec3* u, Index n_nodes, CouplingLayout layout)
{
    // The trial positions of interpolate_velocity's stages (x, x + k1/2, x + k2/2, x + k3)
    // and interpolate_and_advance's update, in the same operations: the same bits.
    if (layout == CouplingLayout::per_node) {
        for_each(n_nodes, [=] CAPFLOW_LAMBDA(Index node) {
            const Vec3 p = x[node];
            const Vec3 k1 = velocity_at(kind, grid, velocity, p);
            const Vec3 k2 = velocity_at(kind, grid, velocity, p + 0.5 * k1);
            const Vec3 k3 = velocity_at(kind, grid, velocity, p + 0.5 * k2);
            const Vec3 k4 = velocity_at(kind, grid, velocity, p + k3);
            u[node] = k1;
            x[node] += (1.0 / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        });
        return;
    }
    // Every lane reads x[node] in each stage before lane 0 moves it: the stage's group sum
    // (warp shuffles) orders the reads before the write.
    for_each_group_sums<Vec3, 4>(
        n_nodes,
        [=] CAPFLOW_LAMBDA(Index node, int lane, int stage, const Vec3* k) {
            Vec3 p = x[node];
            if (stage == 1 || stage == 2)
                p = p + 0.5 * k[stage - 1];
            else if (stage == 3)
                p = p + k[2];
            return velocity_part(kind, grid, velocity, p, lane);
        },
        [=] CAPFLOW_LAMBDA(Index node, const Vec3* k) {
            u[node] = k[0];
            x[node] += (1.0 / 6.0) * (k[0] + 2.0 * k[1] + 2.0 * k[2] + k[3]);
        });
}

template <class Real>
void clear_region(const LatticeGrid& grid, int z_first, int n_z, const SliceRect& rect, Real* field)
{
    const Index n_slice = static_cast<Index>(grid.nx) * grid.ny;
    const Index n = grid.n_cells();
    if (n_z > grid.nz) {
        z_first = 0;
        n_z = grid.nz;
    }
    for_each(rect.n_nodes() * n_z, [=] CAPFLOW_LAMBDA(Index i) {
        const SliceRect::Place p = rect.place(static_cast<std::uint32_t>(i), grid.nx);
        const int k = grid.local_slice(z_first + static_cast<int>(p.slice));
        if (k < 0)
            return;
        const Index cell = static_cast<Index>(k) * n_slice + p.slice_node;
        field[cell] = field[n + cell] = field[2 * n + cell] = Real(0);
    });
}

template <class Real>
void clear_slices(const LatticeGrid& grid, int z_first, int n_z, Real* field)
{
    clear_region(grid, z_first, n_z, SliceRect::whole(grid.nx, grid.ny), field);
}

#define CAPFLOW_INSTANTIATE(Real)                                                                  \
    template void interpolate_velocity<Real>(DeltaKind, const LatticeGrid&, const Real*,           \
                                             const Vec3*, Vec3*, Index, const Vec3*, double,       \
                                             CouplingLayout);                                      \
    template void interpolate_and_advance<Real>(DeltaKind, const LatticeGrid&, const Real*, Vec3*, \
                                                Vec3*, Index, CouplingLayout);                     \
    template void interpolate_rk4_and_advance<Real>(DeltaKind, const LatticeGrid&, const Real*,    \
                                                    Vec3*, Vec3*, Index, CouplingLayout);          \
    template void clear_region<Real>(const LatticeGrid&, int, int, const SliceRect&, Real*);       \
    template void clear_slices<Real>(const LatticeGrid&, int, int, Real*);
CAPFLOW_INSTANTIATE(float)
CAPFLOW_INSTANTIATE(double)
#undef CAPFLOW_INSTANTIATE

} // namespace capflow::ibm
