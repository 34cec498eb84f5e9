#include "capflow/app/capsule_stage.hpp"

#include "capflow/core/device_memory.hpp"
#include "capflow/core/error.hpp"
#include "capflow/core/launch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace capflow::app {

namespace {

/// What the end of a step reduces over the nodes, in one pass: the spreading's bound
/// B = sum |F|_1 and the nodes' bounding box (the reach of the step after next). A monoid
/// under + for reduce.
struct NodeSummary {
    double force_bound;
    Vec3 low, high;
    CAPFLOW_HD NodeSummary operator+(const NodeSummary& o) const
    {
        return {force_bound + o.force_bound,
                {low.x < o.low.x ? low.x : o.low.x, low.y < o.low.y ? low.y : o.low.y,
                 low.z < o.low.z ? low.z : o.low.z},
                {high.x > o.high.x ? high.x : o.high.x, high.y > o.high.y ? high.y : o.high.y,
                 high.z > o.high.z ? high.z : o.high.z}};
    }
};

membrane::TriangleMesh reference_mesh(const io::CapsuleScene& c, double a0)
{
    return c.shape == io::CapsuleShape::biconcave ? membrane::biconcave(c.mesh_level, a0)
                                                  : membrane::icosphere(c.mesh_level, a0);
}

membrane::MembraneParameters parameters_of(const io::CapsuleScene& c, const io::LatticeUnits& u)
{
    membrane::MembraneParameters p;
    p.law = {c.law, u.shear_modulus, c.skalak_c};
    p.bending_modulus = u.bending_modulus;
    p.volume_stiffness = u.volume_stiffness;
    return p;
}

constexpr double infinity = std::numeric_limits<double>::infinity();

/// The slices [first, first + count) that hold every node z of s, padded by `pad` cells;
/// all nz where the box is not finite (a blown-up node, which the run's watch reports;
/// a size cast from NaN would ask the spreading for exabytes) or spans the channel.
void padded_slices(const NodeSummary& s, double pad, int nz, int& first, int& count)
{
    first = 0;
    count = nz;
    const double low = std::floor(s.low.z - pad), high = std::ceil(s.high.z + pad);
    // Node z is unwrapped (it grows with the distance travelled), so bound it before the
    // casts to int as well.
    constexpr double int_safe = 1e9;
    if (!(std::abs(low) < int_safe && std::abs(high) < int_safe) || high - low + 1 > nz)
        return;
    first = static_cast<int>(low);
    count = static_cast<int>(high) - first + 1;
}

/// The cells [low - pad, high + pad] of one direction of the cross-section, within the
/// box [0, n) (cells beyond it are solid and never in a stencil); all n where periodic.
void padded_range(double low, double high, double pad, int n, bool periodic, int& first, int& count)
{
    first = 0;
    count = n;
    if (periodic || !std::isfinite(low) || !std::isfinite(high))
        return;
    first = std::max(0, static_cast<int>(std::floor(low - pad)));
    const int last = std::min(n - 1, static_cast<int>(std::ceil(high + pad)));
    count = std::max(0, last - first + 1);
}

/// The part of the cross-section that holds every node's stencil, padded by `pad`.
SliceRect padded_rect(const NodeSummary& s, double pad, const geometry::Channel& channel)
{
    SliceRect r;
    padded_range(s.low.x, s.high.x, pad, channel.nx, channel.periodic_x(), r.x_first, r.n_x);
    padded_range(s.low.y, s.high.y, pad, channel.ny, false, r.y_first, r.n_y);
    return r;
}

} // namespace

/// The summaries of the last two steps, in turn. A step's reach is taken from the one
/// before last: its reduction ended a whole step ago, so the host reads it without
/// waiting for the coupling just queued, and queues the next step while the GPU runs
/// this one. The nodes move less than 0.2 cells per step (the lattice's velocities), so
/// two steps' motion stays inside the cell of padding the reach adds; a node beyond it
/// is counted as lost (the blow-up watch), never written outside the region.
struct PendingNodeSummary {
    PendingSum<NodeSummary> sums[2];
    int latest = 0;
};

template <class Real>
CapsuleStage<Real>::~CapsuleStage() = default;

namespace {

/// Queues the reduction of the nodes' summary: the spreading queued next reads its
/// bound on the device, the prepare() after next its box on the host.
void start_summary(PendingNodeSummary& summary, const Vec3* x, const Vec3* f, Index n)
{
    const Vec3 empty_low{infinity, infinity, infinity}, empty_high{-infinity, -infinity, -infinity};
    summary.latest ^= 1;
    summary.sums[summary.latest].start(
        n, NodeSummary{0.0, empty_low, empty_high}, [=] CAPFLOW_LAMBDA(Index i) {
            return NodeSummary{ibm::force_bound_term(f[i]), x[i], x[i]};
        });
}

/// The same summary in both slots: where no step came before (setup, restart).
void start_both_summaries(PendingNodeSummary& summary, const Vec3* x, const Vec3* f, Index n)
{
    start_summary(summary, x, f, n);
    start_summary(summary, x, f, n);
}

/// The bound B of the latest summary, on the device.
const double* force_bound(const PendingNodeSummary& summary)
{
    return &summary.sums[summary.latest].device_value()->force_bound;
}

/// The summary of the step before the latest (waits for it, if it is still running).
NodeSummary summary_before_latest(const PendingNodeSummary& summary)
{
    return summary.sums[summary.latest ^ 1].value();
}

} // namespace

template <class Real>
CapsuleStage<Real>::CapsuleStage(const io::Scene& scene, FluidSimulation<Real>& fluid)
    : m_scene(scene), m_units(fluid.units()),
      m_channel(fluid.channel()), m_grid{m_channel.nx,
                                         m_channel.ny,
                                         m_channel.nz,
                                         m_channel.periodic_x(),
                                         fluid.slabs().local_begin(),
                                         fluid.slabs().local_count(),
                                         1},
      m_comm(fluid.communicator()), m_slabs(fluid.slabs()), m_delta(scene.numerics.delta),
      m_spreading(m_delta, m_grid),
      m_rk4(scene.numerics.membrane_integrator == io::MembraneIntegrator::rk4),
      m_membrane(reference_mesh(*scene.capsule, m_units.a0),
                 parameters_of(*scene.capsule, m_units)),
      m_axis_x(0.5 * (m_channel.nx - 1)), m_axis_y(0.5 * (m_channel.ny - 1))
{
    const io::CapsuleScene& c = *scene.capsule;
    const Index n = m_membrane.n_nodes();
    // The capsule starts in its reference shape, displaced along +x from the axis
    // (plates: from the mid-plane x = nx/2, the shear plane y-z through its centre).
    const Vec3 centre{m_axis_x + c.initial_radial_position * m_units.half_width, m_axis_y,
                      c.initial_axial_position * m_channel.nz - 0.5};
    std::vector<Vec3> x = m_membrane.mesh().nodes;
    for (Vec3& v : x)
        v += centre;
    m_x = DeviceBuffer<Vec3>(x);
    m_force = DeviceBuffer<Vec3>(std::vector<Vec3>(static_cast<std::size_t>(n)));
    // The range the first step's prepare() reads.
    m_summary = std::make_unique<PendingNodeSummary>();
    start_both_summaries(*m_summary, m_x.data(), m_force.data(), n);
    for (auto& k : m_k)
        k = DeviceBuffer<Vec3>(n);
    m_velocity = DeviceBuffer<Real>(3 * static_cast<std::size_t>(m_grid.n_cells()));
    fill(m_velocity.data(), static_cast<Index>(m_velocity.size()), Real(0));

    m_stages.push_back("membrane: " + io::to_string(c.law) + " FEM on " +
                       std::to_string(m_membrane.n_triangles()) + " triangles (" +
                       io::to_string(c.shape) + ", level " + std::to_string(c.mesh_level) + ")");
    if (m_units.bending_modulus > 0.0)
        m_stages.push_back("bending: dihedral, k_b/(Gs a0^2) = " +
                           std::to_string(c.bending_modulus));
    if (c.volume_projection)
        m_stages.push_back("volume constraint: projection onto V0 every step");
    if (m_units.volume_stiffness > 0.0)
        m_stages.push_back("volume penalty: k_v a0/Gs = " + std::to_string(c.volume_stiffness));
    m_stages.push_back("coupling: " + io::to_string(m_delta) + " interpolation, " +
                       io::to_string(scene.numerics.membrane_integrator) +
                       " node advance, spreading into the force field");
}

template <class Real>
void CapsuleStage<Real>::interpolate(const Vec3* x, Vec3* u, const Vec3* k, double s) const
{
    ibm::interpolate_velocity(m_delta, m_grid, m_velocity.data(), x, u, m_membrane.n_nodes(), k, s,
                              m_layout);
    if (m_slabs.n_ranks > 1) {
        // Each rank interpolated from the cells it holds: the sum is the velocity.
        std::vector<Vec3> host(static_cast<std::size_t>(m_membrane.n_nodes()));
        memory::copy_to_host(host.data(), u, host.size() * sizeof(Vec3));
        m_comm.sum(&host[0].x, 3 * host.size());
        memory::copy_to_device(u, host.data(), host.size() * sizeof(Vec3));
    }
}

template <class Real>
int CapsuleStage<Real>::owner() const
{
    // The summary this step's reach came from: its reduction has ended (prepare() waited
    // for it), so choosing the owner costs no reduction and no wait of its own.
    const NodeSummary box = summary_before_latest(*m_summary);
    const double centre_z = 0.5 * (box.low.z + box.high.z);
    // Blown-up nodes (the watch reports them at the next sample): rank 0 holds them.
    if (!(std::abs(centre_z) < 1e15))
        return m_slabs.owner_of(0);
    return m_slabs.owner_of(static_cast<long>(std::floor(centre_z + 0.5)));
}

template <class Real>
void CapsuleStage<Real>::broadcast_from(int root)
{
    const std::size_t n = static_cast<std::size_t>(m_membrane.n_nodes());
    std::vector<Vec3> host(2 * n);
    memory::copy_to_host(host.data(), m_x.data(), n * sizeof(Vec3));
    memory::copy_to_host(host.data() + n, m_force.data(), n * sizeof(Vec3));
    m_comm.broadcast(host.data(), host.size() * sizeof(Vec3), root);
    memory::copy_to_device(m_x.data(), host.data(), n * sizeof(Vec3));
    memory::copy_to_device(m_force.data(), host.data() + n, n * sizeof(Vec3));
}

template <class Real>
void CapsuleStage<Real>::advance(FluidSimulation<Real>& fluid)
{
    prepare(fluid);
    couple(fluid);
}

template <class Real>
void CapsuleStage<Real>::prepare(FluidSimulation<Real>& fluid)
{
    // The slices the stencils of this step can reach, from the nodes' box two steps ago
    // (PendingNodeSummary): one cell of padding covers the motion since, RK4's trial
    // positions and the spreading from the new positions; the one region serves the
    // interpolation, the clearing and the spreading.
    const NodeSummary reach = summary_before_latest(*m_summary);
    const double pad = ibm::delta_half_width(m_delta) + 1.0;
    padded_slices(reach, pad, m_channel.nz, m_reach_first, m_reach_count);
    m_reach_rect = padded_rect(reach, pad, m_channel);
    fluid.set_forced_slices(m_reach_first, m_reach_count);
}

template <class Real>
void CapsuleStage<Real>::couple(FluidSimulation<Real>& fluid)
{
    const auto mark = [this](const char* stage) {
        if (m_clock)
            m_clock->mark(stage);
    };
    if (m_clock)
        m_clock->begin();
    const Index n = m_membrane.n_nodes();
    fluid.velocity_in_slices(m_reach_first, m_reach_count, m_reach_rect, m_velocity.data());
    mark("velocity in the reach");

    Vec3* x = m_x.data();
    Vec3 *k1 = m_k[0].data(), *k2 = m_k[1].data(), *k3 = m_k[2].data(), *k4 = m_k[3].data();
    if (m_slabs.n_ranks == 1) {
        // The interpolation is complete on this rank: each node's stages and its advance
        // run in one pass (one kernel in the chain, not four).
        if (m_rk4)
            ibm::interpolate_rk4_and_advance(m_delta, m_grid, m_velocity.data(), x, k1, n,
                                             m_layout);
        else
            ibm::interpolate_and_advance(m_delta, m_grid, m_velocity.data(), x, k1, n, m_layout);
        mark("interpolations + advance");
    } else if (m_rk4) {
        // Each stage's velocity is summed over the ranks before the next uses it.
        interpolate(x, k1);
        interpolate(x, k2, k1, 0.5);
        interpolate(x, k3, k2, 0.5);
        interpolate(x, k4, k3, 1.0);
        for_each(n, [=] CAPFLOW_LAMBDA(Index i) {
            x[i] += (1.0 / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        });
        mark("interpolations (summed over ranks) + advance");
    } else {
        interpolate(x, k1);
        for_each(n, [=] CAPFLOW_LAMBDA(Index i) { x[i] += k1[i]; });
        mark("interpolation (summed over ranks) + advance");
    }
    // The owner (the rank holding the capsule's centre) projects the volume and computes
    // the membrane forces; the others receive its nodes and forces.
    const int owner_rank = m_slabs.n_ranks > 1 ? owner() : 0;
    if (m_slabs.rank == owner_rank) {
        if (m_scene.capsule->volume_projection) {
            m_membrane.project_volume(x);
            mark("volume projection");
        }
        m_membrane.compute_forces(x, m_force.data());
        mark("membrane forces");
    }
    if (m_slabs.n_ranks > 1) {
        broadcast_from(owner_rank);
        mark("broadcast of nodes and forces");
    }

    start_summary(*m_summary, x, m_force.data(), n);
    mark("node summary");
    m_spreading.spread(x, m_force.data(), n, m_reach_first, m_reach_count, m_reach_rect,
                       fluid.force_field(), force_bound(*m_summary));
    mark("spreading");
}

template <class Real>
void CapsuleStage<Real>::restore(const std::vector<Vec3>& positions,
                                 const std::vector<Vec3>& forces, FluidSimulation<Real>& fluid)
{
    const Index n = m_membrane.n_nodes();
    if (static_cast<Index>(positions.size()) != n || static_cast<Index>(forces.size()) != n)
        throw Error("restore: the checkpoint's membrane has " + std::to_string(positions.size()) +
                    " nodes, the scene's " + std::to_string(n));
    m_x.copy_from_host(positions);
    m_force.copy_from_host(forces);
    Real* field = fluid.force_field();
    ibm::clear_slices(m_grid, 0, m_channel.nz, field);
    // The range of the restored nodes, for this spreading and the next advance().
    start_both_summaries(*m_summary, m_x.data(), m_force.data(), n);
    const NodeSummary reach = summary_before_latest(*m_summary);
    padded_slices(reach, ibm::delta_half_width(m_delta), m_channel.nz, m_reach_first,
                  m_reach_count);
    m_reach_rect = padded_rect(reach, ibm::delta_half_width(m_delta), m_channel);
    m_spreading.spread(m_x.data(), m_force.data(), n, m_reach_first, m_reach_count, m_reach_rect,
                       field, force_bound(*m_summary));
    fluid.set_forced_slices(m_reach_first, m_reach_count);
}

template <class Real>
long CapsuleStage<Real>::nodes_outside() const
{
    const Vec3* x = m_x.data();
    const double ax = m_axis_x, ay = m_axis_y, r = m_units.half_width;
    const double hx = m_channel.shape == geometry::Shape::duct ? m_channel.half_width_x : r;
    const int shape = static_cast<int>(m_channel.shape);
    const int tube = static_cast<int>(geometry::Shape::tube);
    const int plates = static_cast<int>(geometry::Shape::plates);
    return reduce(m_membrane.n_nodes(), 0L, [=] CAPFLOW_LAMBDA(Index i) {
        const double dx = x[i].x - ax, dy = x[i].y - ay;
        bool inside;
        if (shape == tube)
            inside = dx * dx + dy * dy < r * r;
        else if (shape == plates)
            inside = dy * dy < r * r;
        else
            inside = dx * dx < hx * hx && dy * dy < r * r;
        return inside ? 0L : 1L;
    });
}

template <class Real>
long CapsuleStage<Real>::spread_contributions_lost() const
{
    return m_comm.sum(static_cast<long>(m_spreading.lost_contributions()));
}

template <class Real>
double CapsuleStage<Real>::largest_value() const
{
    const Vec3* x = m_x.data();
    const Vec3* f = m_force.data();
    const double ax = m_axis_x, ay = m_axis_y;
    // A sum of magnitudes: any NaN or infinity in a node makes it non-finite.
    return reduce(m_membrane.n_nodes(), 0.0, [=] CAPFLOW_LAMBDA(Index i) {
        const double z_check = std::isfinite(x[i].z) ? 0.0 : x[i].z;
        return std::fabs(x[i].x - ax) + std::fabs(x[i].y - ay) + std::fabs(f[i].x) +
               std::fabs(f[i].y) + std::fabs(f[i].z) + z_check;
    });
}

template <class Real>
CapsuleSample CapsuleStage<Real>::sample() const
{
    const std::vector<Vec3> x = m_x.to_host();
    const analysis::CapsuleShape shape = analysis::measure_shape(x, m_membrane.mesh(), 0);
    const analysis::TensionStats tension = analysis::membrane_tensions(
        x, m_membrane.mesh(), m_membrane.reference_elements(), m_membrane.parameters().law);
    CapsuleSample s;
    const double h = m_units.half_width;
    s.x_over_R = (shape.centroid.x - m_axis_x) / h;
    s.y_over_R = (shape.centroid.y - m_axis_y) / h;
    s.r_over_R = m_channel.shape == geometry::Shape::plates
                     ? std::abs(s.y_over_R)
                     : std::sqrt(s.x_over_R * s.x_over_R + s.y_over_R * s.y_over_R);
    s.z_over_D = (shape.centroid.z + 0.5) / (2.0 * h);
    s.d12 = shape.taylor_d12;
    s.d_shear_plane = shape.taylor_shear_plane;
    const double gs = m_units.shear_modulus;
    s.t_iso_mean = tension.t_iso_mean / gs;
    s.t_iso_max = tension.t_iso_max / gs;
    s.volume_error = shape.volume / m_membrane.reference_volume() - 1.0;
    s.area_error = shape.area / m_membrane.reference_area() - 1.0;
    return s;
}

template class CapsuleStage<float>;
template class CapsuleStage<double>;

} // namespace capflow::app
