#include "capflow/lbm/fluid_kernels.hpp"

#include "capflow/core/error.hpp"
#include "capflow/core/launch.hpp"
#include "capflow/core/unfused.hpp"
#include "capflow/lbm/kernels/equilibrium.hpp"
#include "stream_collide_launch.hpp"

#include <cmath>

namespace capflow::lbm {

template <class Real>
StreamCollideFn<Real> select_stream_collide(CollisionKind collision, WallRuleKind wall,
                                            bool with_force_field, bool generic, CacheHint hint)
{
    if (hint == CacheHint::evict_first && (generic || with_force_field))
        throw Error("select_stream_collide: the streaming hint is for the specialised kernel "
                    "without the force field");
    if (generic)
        return detail::select_generic<Real>();
    switch (collision) {
    case CollisionKind::bgk:
        return detail::select_bgk<Real>(wall, with_force_field, hint);
    case CollisionKind::trt:
        return detail::select_trt<Real>(wall, with_force_field, hint);
    default:
        return detail::select_mrt<Real>(wall, with_force_field, hint);
    }
}

std::string stream_collide_name(CollisionKind collision, WallRuleKind wall, bool with_force_field,
                                bool generic)
{
    if (generic)
        return "stream_collide<runtime collision, runtime wall, force field>";
    const char* c = collision == CollisionKind::bgk   ? "bgk"
                    : collision == CollisionKind::trt ? "trt"
                                                      : "mrt";
    const char* w = wall == WallRuleKind::bouzidi ? "bouzidi" : "bounce-back";
    return std::string("stream_collide<") + c + ", " + w + ", " +
           (with_force_field ? "force field" : "uniform force") + ">";
}

namespace {

/// Moments of the fluid node `node` of slice z, box cell `cell`, with the half-force
/// correction of the uniform force (bx, by, bz) plus the force field where there is one.
template <class Real, class Stored>
CAPFLOW_HD inline Moments<Real> cell_moments(const Stored* f, const LatticeView<Real>& v,
                                             const Real* force, Real bx, Real by, Real bz,
                                             Index cell, Index node, Index z)
{
    const Index n = v.shape.n_cells();
    // A rank holds fewer than 2^32 cells: 32-bit divisions.
    const auto nx = static_cast<std::uint32_t>(v.shape.nx),
               node32 = static_cast<std::uint32_t>(node);
    const std::uint32_t y = node32 / nx, x = node32 - y * nx;
    Real g[n_velocities];
    pull<RuntimeWallRule>(f, v, v.stored_cell(x, y, z), CellPlace{x, y, z, node}, g);
    if (force != nullptr) {
        bx += force[cell];
        by += force[n + cell];
        bz += force[2 * n + cell];
    }
    return moments_of(g, bx, by, bz);
}

/// Calls run(populations) with the lattice's current populations as their stored type.
/// (Not a generic lambda: nvcc allows no device lambda inside one.)
#define CAPFLOW_WITH_STORED(lattice, run, ...)                                                     \
    do {                                                                                           \
        if constexpr (std::is_same_v<Real, float>)                                                 \
            if ((lattice).format() == PopulationFormat::fp16s) {                                   \
                run((lattice).template populations_as<Fp16s>(), __VA_ARGS__);                      \
                return;                                                                            \
            }                                                                                      \
        run((lattice).template populations_as<Real>(), __VA_ARGS__);                               \
    } while (false)

template <class Real, class Stored>
void moments_of(const Stored* f, const Lattice<Real>& lattice, WallRuleKind wall,
                const Real* body_force, Real* density_deviation, Real* velocity)
{
    const LatticeView<Real> v = lattice.view(wall);
    const Real* force = lattice.has_force_field() ? lattice.force_field() : nullptr;
    const Real bx = body_force[0], by = body_force[1], bz = body_force[2];
    for_each(lattice.n_cells(), [=] CAPFLOW_LAMBDA(Index cell) {
        const Index n = v.shape.n_cells(), n_slice = v.shape.n_slice();
        const Index z = cell / n_slice, slice_node = cell - z * n_slice;
        if (v.kind[slice_node] == 0) {
            density_deviation[cell] = 0;
            velocity[cell] = velocity[n + cell] = velocity[2 * n + cell] = 0;
            return;
        }
        const Moments<Real> m = cell_moments(f, v, force, bx, by, bz, cell, slice_node, z);
        density_deviation[cell] = m.density_deviation;
        velocity[cell] = m.ux;
        velocity[n + cell] = m.uy;
        velocity[2 * n + cell] = m.uz;
    });
}

template <class Real, class Stored>
void velocity_slices_of(const Stored* f, const Lattice<Real>& lattice, WallRuleKind wall,
                        const Real* body_force, int z_first, int n_z, const SliceRect& rect,
                        Real* velocity)
{
    const LatticeView<Real> v = lattice.view(wall);
    const Real* force = lattice.has_force_field() ? lattice.force_field() : nullptr;
    const Real bx = body_force[0], by = body_force[1], bz = body_force[2];
    const Index n_slice = v.shape.n_slice();
    const auto nz = static_cast<int>(v.shape.nz), nx = static_cast<int>(v.shape.nx);
    if (n_z > nz) {
        z_first = 0;
        n_z = nz;
    }
    for_each(rect.n_nodes() * n_z, [=] CAPFLOW_LAMBDA(Index i) {
        const Index n = v.shape.n_cells();
        // A rank holds fewer than 2^32 cells: 32-bit divisions.
        const SliceRect::Place p = rect.place(static_cast<std::uint32_t>(i), nx);
        int k = (z_first + static_cast<int>(p.slice)) % nz;
        if (k < 0)
            k += nz;
        const Index slice_node = p.slice_node;
        const Index cell = static_cast<Index>(k) * n_slice + slice_node;
        if (v.kind[slice_node] == 0) {
            velocity[cell] = velocity[n + cell] = velocity[2 * n + cell] = 0;
            return;
        }
        const Moments<Real> m = cell_moments(f, v, force, bx, by, bz, cell, slice_node, k);
        velocity[cell] = m.ux;
        velocity[n + cell] = m.uy;
        velocity[2 * n + cell] = m.uz;
    });
}

template <class WallRule, class Real, class Stored>
void wall_pass(const Stored* f, Lattice<Real>& lattice, WallRuleKind wall, Index first_slice,
               Index n_slices)
{
    const Index per_slice = lattice.links_per_slice();
    const LatticeView<Real> v = lattice.view(wall);
    Real* incoming = lattice.wall_incoming();
    const std::uint32_t* order = lattice.link_pass_order();
    const auto links = static_cast<std::uint32_t>(per_slice);
    for_each(n_slices * per_slice, [=] CAPFLOW_LAMBDA(Index i) {
        // A rank's box holds fewer than 2^32 links (fewer than its cells): 32-bit division.
        const auto j = static_cast<std::uint32_t>(i);
        const std::uint32_t s = j / links, link = order[j - s * links];
        const Index z = first_slice + s;
        incoming[z * per_slice + link] = wall_link_incoming<WallRule>(f, v, z, link);
    });
}

template <class Real, class Stored>
void wall_incoming_of(const Stored* f, Lattice<Real>& lattice, WallRuleKind wall, Index first_slice,
                      Index n_slices)
{
    if (wall == WallRuleKind::bouzidi)
        wall_pass<BouzidiWall>(f, lattice, wall, first_slice, n_slices);
    else
        wall_pass<BounceBackWall>(f, lattice, wall, first_slice, n_slices);
}

template <class Real, class Stored>
void equilibrium_of(Stored* f, Lattice<Real>& lattice, const DeviceBuffer<Real>& uz_slice,
                    const Real* body_force)
{
    const Real* uz = uz_slice.data();
    const Index n = lattice.n_stored(), per_slice = lattice.stored_per_slice();
    const Index nx = lattice.shape().nx;
    // The slice node of each stored cell of a slice (the sparse storage), or none (the box).
    const StoredNode* nodes =
        lattice.storage() == PopulationStorage::sparse ? lattice.stored_slice_nodes() : nullptr;
    const Real bx = body_force[0], by = body_force[1], bz = body_force[2];
    for_each(n, [=] CAPFLOW_LAMBDA(Index cell) {
        const Index in_slice = cell % per_slice;
        const Index node = nodes == nullptr ? in_slice
                                            : (nodes[in_slice].place & 0xffffu) +
                                                  nx * (nodes[in_slice].place >> 16);
        Moments<Real> m{Real(0), -Real(0.5) * bx, -Real(0.5) * by, uz[node] - Real(0.5) * bz};
        CAPFLOW_UNROLL
        for (int q = 0; q < n_velocities; ++q)
            f[q * n + cell] = stored_population<Stored>(equilibrium_shifted(q, m));
    });
}

template <class Real, class Stored>
void density_deviation_of(const Stored* f, const Lattice<Real>& lattice, Index first_slice,
                          Index n_slices, std::vector<double>& sums)
{
    const LatticeView<Real> v = lattice.view(WallRuleKind::bounce_back);
    const Index n_slice = v.shape.n_slice();
    const Index nx = v.shape.nx;
    sums = segmented_reduce(n_slices, n_slice, 0.0, [=] CAPFLOW_LAMBDA(Index slice, Index node) {
        if (v.kind[node] == 0)
            return 0.0;
        const Index y = node / nx;
        const Index cell = v.stored_cell(node - y * nx, y, first_slice + slice);
        double sum = 0.0;
        CAPFLOW_UNROLL
        for (int q = 0; q < n_velocities; ++q)
            sum +=
                static_cast<double>(population_value<Real>(f[q * v.n_stored + cell]) + v.shift(q));
        return sum;
    });
}

} // namespace

template <class Real>
void compute_moments(const Lattice<Real>& lattice, WallRuleKind wall, const Real* body_force,
                     Real* density_deviation, Real* velocity)
{
    CAPFLOW_WITH_STORED(lattice, moments_of, lattice, wall, body_force, density_deviation,
                        velocity);
}

template <class Real>
void compute_velocity_slices(const Lattice<Real>& lattice, WallRuleKind wall,
                             const Real* body_force, int z_first, int n_z, const SliceRect& rect,
                             Real* velocity)
{
    CAPFLOW_WITH_STORED(lattice, velocity_slices_of, lattice, wall, body_force, z_first, n_z, rect,
                        velocity);
}

template <class Real>
void compute_wall_incoming(Lattice<Real>& lattice, WallRuleKind wall, Index first_slice,
                           Index n_slices)
{
    if (lattice.links_per_slice() == 0 || n_slices <= 0)
        return;
    CAPFLOW_WITH_STORED(lattice, wall_incoming_of, lattice, wall, first_slice, n_slices);
}

template <class Real>
void initialise_equilibrium(Lattice<Real>& lattice, const DeviceBuffer<Real>& uz_slice,
                            const Real* body_force)
{
    if (static_cast<Index>(uz_slice.size()) != lattice.shape().n_slice())
        throw Error("initialise_equilibrium: the velocity slice does not match the lattice");
    CAPFLOW_WITH_STORED(lattice, equilibrium_of, lattice, uz_slice, body_force);
}

template <class Real>
std::vector<double> slice_density_deviation(const Lattice<Real>& lattice, Index first_slice,
                                            Index n_slices)
{
    std::vector<double> sums;
    if constexpr (std::is_same_v<Real, float>)
        if (lattice.format() == PopulationFormat::fp16s) {
            density_deviation_of(lattice.template populations_as<Fp16s>(), lattice, first_slice,
                                 n_slices, sums);
            return sums;
        }
    density_deviation_of(lattice.populations(), lattice, first_slice, n_slices, sums);
    return sums;
}

#undef CAPFLOW_WITH_STORED

template <class Real>
void velocity_slice_sums(const Real* velocity, Index n_cells, Index n_section, int n_slices,
                         const std::uint8_t* section_role, const double* section_exact,
                         double* sums)
{
    const Real* u = velocity;
    const Index n = n_cells;
    for_each(n_slices, [=] CAPFLOW_LAMBDA(Index slice) {
        const Index first = (slice + 1) * n_section;
        double flow = 0.0, error2 = 0.0, centre = 0.0, umax = 0.0, where = -1.0;
        for (Index sn = 0; sn < n_section; ++sn) {
            const std::uint8_t role = section_role[sn];
            if (role == 0)
                continue;
            const Index c = first + sn;
            const double ux = u[c], uy = u[n + c], uz = u[2 * n + c], dz = uz - section_exact[sn];
            const double transverse = unfused_add(unfused_mul(ux, ux), unfused_mul(uy, uy));
            flow = unfused_add(flow, uz);
            error2 = unfused_add(error2, unfused_add(transverse, unfused_mul(dz, dz)));
            const double speed = std::sqrt(unfused_add(transverse, unfused_mul(uz, uz)));
            if (!std::isnan(umax) && !(speed <= umax)) {
                umax = speed;
                where = static_cast<double>(sn);
            }
            if (role == 2)
                centre = unfused_add(centre, uz);
        }
        double* out = sums + velocity_slice_sum_count * slice;
        out[0] = flow;
        out[1] = error2;
        out[2] = centre;
        out[3] = umax;
        out[4] = where;
    });
}

#define CAPFLOW_INSTANTIATE(Real)                                                                  \
    template StreamCollideFn<Real> select_stream_collide<Real>(CollisionKind, WallRuleKind, bool,  \
                                                               bool, CacheHint);                   \
    template void compute_moments<Real>(const Lattice<Real>&, WallRuleKind, const Real*, Real*,    \
                                        Real*);                                                    \
    template void compute_velocity_slices<Real>(const Lattice<Real>&, WallRuleKind, const Real*,   \
                                                int, int, const SliceRect&, Real*);                \
    template void compute_wall_incoming<Real>(Lattice<Real>&, WallRuleKind, Index, Index);         \
    template void velocity_slice_sums<Real>(const Real*, Index, Index, int, const std::uint8_t*,   \
                                            const double*, double*);                               \
    template void initialise_equilibrium<Real>(Lattice<Real>&, const DeviceBuffer<Real>&,          \
                                               const Real*);                                       \
    template std::vector<double> slice_density_deviation<Real>(const Lattice<Real>&, Index, Index);
CAPFLOW_INSTANTIATE(float)
CAPFLOW_INSTANTIATE(double)
#undef CAPFLOW_INSTANTIATE

} // namespace capflow::lbm
