#include "capflow/app/fluid_simulation.hpp"

#include "capflow/core/device_buffer.hpp"
#include "capflow/core/error.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

namespace capflow::app {

namespace {

/// This rank's lattice: its slab plus one ghost slice on each side. A single slab is
/// its own z-neighbour: the pull wraps at its ends, and its ghosts are not used.
lbm::LatticeShape lattice_shape(const geometry::Channel& channel,
                                const parallel::SlabDecomposition& slabs)
{
    lbm::LatticeShape shape;
    shape.nx = channel.nx;
    shape.ny = channel.ny;
    shape.nz = slabs.local_count() + 2;
    shape.periodic_x = channel.periodic_x();
    if (slabs.n_ranks == 1) {
        shape.ring_first = 1;
        shape.ring_count = slabs.local_count();
    }
    return shape;
}

lbm::SliceBoundary slice_boundary(const geometry::WallLinks& links)
{
    return {links.kind, links.link_mask, links.link_offset, links.fraction, links.wall_velocity_z};
}

analysis::Drive drive_of(const io::LatticeUnits& u)
{
    return {u.body_force0, u.amplitude, u.omega};
}

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

} // namespace

template <class Real>
FluidSimulation<Real>::FluidSimulation(const io::Scene& scene, bool generic_kernel,
                                       parallel::Communicator comm)
    : m_comm(comm), m_scene(scene), m_units(io::derive_units(scene)),
      m_channel(io::make_channel(scene, m_units)),
      m_slabs(parallel::SlabDecomposition::make(m_channel.nz, m_comm.size(), m_comm.rank())),
      m_exact(analysis::ExactFlow::make(m_channel, m_units.viscosity, drive_of(m_units))),
      m_links(geometry::build_wall_links(m_channel)), m_n_fluid_slice(m_links.n_fluid),
      m_n_boundary_slice(m_links.n_boundary), m_n_links_slice(m_links.n_links),
      m_lattice(lattice_shape(m_channel, m_slabs), slice_boundary(m_links),
                generic_kernel || scene.capsule.has_value(), scene.numerics.storage,
                scene.numerics.population_format),
      m_halo(make_halo(m_comm, m_slabs, m_lattice))
{
    const io::NumericsScene& n = scene.numerics;
    m_inputs.rates = lbm::make_collision_rates<Real>(n.collision, m_units.tau, n.trt_magic);
    m_inputs.wall_rule = scene.channel.wall;
    // Local slice 1 is the slab's first, global slice local_begin.
    m_inputs.rounding_z_offset = m_slabs.local_begin() - 1;
    // Only a capsule needs the per-cell force field (the generic kernel always reads it).
    const bool with_force_field = scene.capsule.has_value();
    m_stream_collide = lbm::select_stream_collide<Real>(n.collision, scene.channel.wall,
                                                        with_force_field, generic_kernel);
    // Slices outside the capsule's reach skip the force-field read (12 or 24 bytes of
    // the 164 or 328 a forced cell update moves). Beside a capsule's chain, 16-bit
    // populations load and store with the streaming hint, so that the chain's data stay
    // in L2 (lbm/kernels/population_access.hpp).
    const bool streaming_hint = with_force_field && !generic_kernel &&
                                std::is_same_v<Real, float> &&
                                n.population_format == lbm::PopulationFormat::fp16s;
    m_stream_collide_unforced = lbm::select_stream_collide<Real>(
        n.collision, scene.channel.wall, false, generic_kernel,
        streaming_hint ? lbm::CacheHint::evict_first : lbm::CacheHint::keep);
    m_forced_count = m_channel.nz;

    if (scene.flow.drive == io::DriveKind::shear)
        m_stages.push_back("drive: moving walls (U = +-" + std::to_string(m_units.max_velocity) +
                           ")");
    else if (m_units.pulsatile())
        m_stages.push_back("drive: pulsatile body force F0 (1 + A sin(2 pi f t))");
    else
        m_stages.push_back("drive: steady body force F0");
    m_stages.push_back(
        "fluid: " +
        lbm::stream_collide_name(n.collision, scene.channel.wall, with_force_field,
                                 generic_kernel) +
        " in " + io::to_string(n.precision) +
        (n.population_format == lbm::PopulationFormat::fp16s ? " (populations stored in fp16s)"
                                                             : "") +
        ", " +
        (n.storage == lbm::PopulationStorage::sparse
             ? std::to_string(m_lattice.stored_per_slice()) + " of " +
                   std::to_string(m_channel.nx * m_channel.ny) + " cells a slice stored (sparse)"
             : std::string("every cell of the box stored")) +
        (streaming_hint ? "; the slices beside the capsule's chain with the streaming cache hint"
                        : ""));
    m_stages.push_back("walls: " + io::to_string(scene.channel.wall) + " on " +
                       std::to_string(m_n_links_slice) + " cut links per slice");
    m_mass_correction = scene.channel.wall == lbm::WallRuleKind::bouzidi;
    if (m_mass_correction)
        m_stages.push_back("mass correction: every " + std::to_string(mass_correction_interval) +
                           " steps (Bouzidi walls do not conserve mass), folded into the "
                           "next step's reads");

    // Initial state: the exact developed flow where the scene asks for it, else rest.
    std::vector<Real> uz(static_cast<std::size_t>(m_channel.nx) * m_channel.ny, Real(0));
    if (scene.flow.initial == io::InitialFlow::developed) {
        if (!m_exact)
            throw InputError("flow.initial", "'developed' needs an exact solution for this "
                                             "channel and drive: use \"rest\"");
        for (int j = 0; j < m_channel.ny; ++j)
            for (int i = 0; i < m_channel.nx; ++i)
                if (m_links.kind[static_cast<std::size_t>(j) * m_channel.nx + i] != 0)
                    uz[static_cast<std::size_t>(j) * m_channel.nx + i] = static_cast<Real>(
                        m_exact->velocity(m_channel.node_x(i), m_channel.node_y(j), 0.0));
    }
    const DeviceBuffer<Real> uz_slice(uz);
    const Real force[3] = {0, 0, static_cast<Real>(body_force_z(0))};
    lbm::initialise_equilibrium(m_lattice, uz_slice, force);
    if (m_mass_correction)
        m_target_mass = total_mass();
    if (m_slabs.n_ranks > 1)
        m_stages.push_back("halo: z-slabs over " + std::to_string(m_slabs.n_ranks) +
                           " ranks, 5 populations per face, " +
                           (std::visit([](const auto& h) { return h.host_staged(); }, m_halo)
                                ? "host-staged"
                                : "sent from the face buffers in place (no host staging)") +
                           ", overlapped with the slab interior");
}

template <class Real>
typename FluidSimulation<Real>::Halo
FluidSimulation<Real>::make_halo(parallel::Communicator& comm,
                                 const parallel::SlabDecomposition& slabs,
                                 const lbm::Lattice<Real>& lattice)
{
    if (lattice.format() == lbm::PopulationFormat::fp16s)
        return Halo(std::in_place_index<1>, comm, slabs, lattice.stored_per_slice());
    return Halo(std::in_place_index<0>, comm, slabs, lattice.stored_per_slice());
}

template <class Real>
template <class F>
void FluidSimulation<Real>::with_halo(Populations which, F f)
{
    std::visit(
        [&](auto& halo) {
            using Stored = typename std::decay_t<decltype(halo)>::Element;
            f(halo, which == Populations::next ? m_lattice.template next_populations_as<Stored>()
                                               : m_lattice.template populations_as<Stored>());
        },
        m_halo);
}

template <class Real>
void FluidSimulation<Real>::start_halo(Populations which)
{
    with_halo(which, [](auto& halo, auto* f) { halo.start(f); });
}

template <class Real>
void FluidSimulation<Real>::finish_halo(Populations which)
{
    with_halo(which, [](auto& halo, auto* f) { halo.finish(f); });
}

template <class Real>
double FluidSimulation<Real>::halo_bytes() const
{
    if (m_slabs.n_ranks == 1)
        return 0.0;
    return std::visit([](const auto& halo) { return halo.bytes_sent(); }, m_halo);
}

template <class Real>
double FluidSimulation<Real>::total_mass() const
{
    // Per-slice sums added in global slice order: the same on any number of ranks.
    const std::vector<double> local =
        lbm::slice_density_deviation(m_lattice, 1, m_slabs.local_count());
    double total = 0.0;
    for (const double v : m_comm.all_gather(local))
        total += v;
    return total;
}

template <class Real>
double FluidSimulation<Real>::body_force_z(long step) const
{
    if (!m_units.pulsatile())
        return m_units.body_force0;
    return m_units.body_force0 *
           (1.0 + m_units.amplitude * std::sin(m_units.omega * static_cast<double>(step)));
}

template <class Real>
void FluidSimulation<Real>::advance()
{
    m_inputs.body_force[2] = static_cast<Real>(body_force_z(m_step));
    m_inputs.rounding_step = static_cast<std::uint32_t>(m_step);
    const Index nl = m_slabs.local_count();
    wall_pass();
    if (m_slabs.n_ranks == 1) {
        stream_collide(1, nl);
        start_halo(Populations::next);
    } else {
        // Faces first, then the interior while the faces travel.
        stream_collide(1, 1);
        if (nl > 1)
            stream_collide(nl, 1);
        start_halo(Populations::next);
        if (nl > 2)
            stream_collide(2, nl - 2);
    }
    finish_step();
}

template <class Real>
void FluidSimulation<Real>::advance_with_coupling(const std::function<void()>& coupling)
{
    m_inputs.body_force[2] = static_cast<Real>(body_force_z(m_step));
    m_inputs.rounding_step = static_cast<std::uint32_t>(m_step);
    const int nl = m_slabs.local_count();
    // The coupling reads the populations of this step: everything queued so far. The
    // wall pass writes only its own array, so the coupling need not wait for it.
    m_fluid_ready.record();
    wall_pass();
    // On several ranks the faces go first and travel while the interior and the coupling
    // run, unless the capsule forces a face: then the halo waits for the coupling.
    const bool faces_first = m_slabs.n_ranks > 1 && !slice_forced(1) && !slice_forced(nl);
    int first = 1, count = nl;
    if (faces_first) {
        stream_collide(1, 1);
        if (nl > 1)
            stream_collide(nl, 1);
        start_halo(Populations::next);
        first = 2;
        count = nl - 2;
    }
    if (count > 0)
        stream_collide(first, count, Slices::unforced);
    if (!m_coupling_stream)
        m_coupling_stream = std::make_unique<Stream>(true);
    {
        // The host waits in the coupling's copies and collectives for this stream alone:
        // the unforced slices queued above run meanwhile.
        const StreamScope in(*m_coupling_stream);
        m_fluid_ready.wait();
        coupling();
        m_coupled.record();
    }
    m_coupled.wait();
    if (count > 0)
        stream_collide(first, count, Slices::forced);
    if (!faces_first)
        start_halo(Populations::next);
    finish_step();
}

template <class Real>
void FluidSimulation<Real>::wall_pass()
{
    if (m_lattice.wall_stage() == lbm::WallStage::separate)
        lbm::compute_wall_incoming(m_lattice, m_inputs.wall_rule, 1, m_slabs.local_count());
}

template <class Real>
void FluidSimulation<Real>::finish_step()
{
    finish_halo(Populations::next);
    m_lattice.swap();
    ++m_step;
    if (m_mass_correction && m_step % mass_correction_interval == 0)
        m_lattice.shift_density((m_target_mass - total_mass()) /
                                static_cast<double>(n_fluid_cells()));
}

template <class Real>
bool FluidSimulation<Real>::slice_forced(int local) const
{
    const int nz = m_channel.nz, global = m_slabs.local_begin() + local - 1;
    return ((global - m_forced_first) % nz + nz) % nz < m_forced_count;
}

template <class Real>
void FluidSimulation<Real>::stream_collide(int first_local, int n_local, Slices which)
{
    // Runs of local slices that are all forced or all unforced, one launch each.
    int run_first = first_local;
    while (run_first < first_local + n_local) {
        const bool run_forced = slice_forced(run_first);
        int run_end = run_first + 1;
        while (run_end < first_local + n_local && slice_forced(run_end) == run_forced)
            ++run_end;
        if (which == Slices::all || run_forced == (which == Slices::forced))
            (run_forced ? m_stream_collide : m_stream_collide_unforced)(
                m_lattice, m_inputs, run_first, run_end - run_first);
        run_first = run_end;
    }
}

template <class Real>
void FluidSimulation<Real>::set_forced_slices(int z_first, int n_z)
{
    const int nz = m_channel.nz;
    m_forced_first = ((z_first % nz) + nz) % nz;
    m_forced_count = n_z < 0 ? 0 : (n_z > nz ? nz : n_z);
}

template <class Real>
void FluidSimulation<Real>::restore(const std::vector<Real>& slab, long step, double target_mass)
{
    const auto n = static_cast<std::size_t>(m_lattice.n_cells());
    const auto n_slice = static_cast<std::size_t>(m_channel.nx) * m_channel.ny;
    const auto block = n_slice * static_cast<std::size_t>(m_slabs.local_count());
    if (slab.size() != lbm::n_velocities * block)
        throw Error("restore: the slab does not match this rank's lattice");
    std::vector<Real> all = m_lattice.populations_to_host();
    for (std::size_t q = 0; q < lbm::n_velocities; ++q)
        std::copy(slab.begin() + q * block, slab.begin() + (q + 1) * block,
                  all.begin() + q * n + n_slice);
    m_lattice.load_populations(all);
    exchange_halo();
    m_step = step;
    m_target_mass = target_mass;
}

template <class Real>
void FluidSimulation<Real>::exchange_halo()
{
    start_halo(Populations::current);
    finish_halo(Populations::current);
}

template <class Real>
void FluidSimulation<Real>::moments_to_host(std::vector<Real>& density_deviation,
                                            std::vector<Real>& velocity) const
{
    const auto n = static_cast<std::size_t>(m_lattice.n_cells());
    DeviceBuffer<Real> density(n), u(3 * n);
    const Real force[3] = {0, 0, static_cast<Real>(body_force_z(m_step))};
    lbm::compute_moments(m_lattice, m_inputs.wall_rule, force, density.data(), u.data());
    density_deviation = density.to_host();
    velocity = u.to_host();
}

template <class Real>
const Real* FluidSimulation<Real>::kept_velocity() const
{
    const auto n = static_cast<std::size_t>(m_lattice.n_cells());
    if (m_sample_velocity.size() == 0) {
        m_sample_density = DeviceBuffer<Real>(n);
        m_sample_velocity = DeviceBuffer<Real>(3 * n);
    }
    const Real force[3] = {0, 0, static_cast<Real>(body_force_z(m_step))};
    lbm::compute_moments(m_lattice, m_inputs.wall_rule, force, m_sample_density.data(),
                         m_sample_velocity.data());
    return m_sample_velocity.data();
}

template <class Real>
std::vector<Real> FluidSimulation<Real>::velocity_to_host() const
{
    kept_velocity();
    return m_sample_velocity.to_host();
}

template <class Real>
void FluidSimulation<Real>::velocity_in_slices(int z_first, int n_z, const SliceRect& rect,
                                               Real* velocity) const
{
    const Real force[3] = {0, 0, static_cast<Real>(body_force_z(m_step))};
    // The part of the global range this rank holds, as runs of contiguous local slices.
    const int nz = m_channel.nz, begin = m_slabs.local_begin(), nl = m_slabs.local_count();
    if (n_z > nz) {
        z_first = 0;
        n_z = nz;
    }
    int run_first = -1, run_count = 0;
    for (int g = z_first; g < z_first + n_z; ++g) {
        const int k = ((g % nz) + nz) % nz - begin;
        const bool held = k >= 0 && k < nl;
        if (held && run_count > 0 && k + 1 == run_first + run_count) {
            ++run_count;
            continue;
        }
        if (run_count > 0)
            lbm::compute_velocity_slices(m_lattice, m_inputs.wall_rule, force, run_first, run_count,
                                         rect, velocity);
        run_first = held ? k + 1 : -1;
        run_count = held ? 1 : 0;
    }
    if (run_count > 0)
        lbm::compute_velocity_slices(m_lattice, m_inputs.wall_rule, force, run_first, run_count,
                                     rect, velocity);
}

template <class Real>
std::vector<Real> FluidSimulation<Real>::slab_populations() const
{
    const std::vector<Real> all = m_lattice.populations_to_host();
    const auto n = static_cast<std::size_t>(m_lattice.n_cells());
    const auto n_slice = static_cast<std::size_t>(m_channel.nx) * m_channel.ny;
    const auto slab = n_slice * static_cast<std::size_t>(m_slabs.local_count());
    std::vector<Real> out;
    out.reserve(lbm::n_velocities * slab);
    for (int q = 0; q < lbm::n_velocities; ++q)
        out.insert(out.end(), all.begin() + q * n + n_slice, all.begin() + q * n + n_slice + slab);
    // A pending density shift, added as the pull would add it: the state a restart loads.
    if (m_lattice.density_shift() != 0.0)
        for (int q = 0; q < lbm::n_velocities; ++q) {
            const Real shift = m_lattice.population_shift(q);
            for (std::size_t c = 0; c < slab; ++c)
                if (m_links.kind[c % n_slice] != 0)
                    out[q * slab + c] += shift;
        }
    return out;
}

template <class Real>
FlowSample FluidSimulation<Real>::sample() const
{
    const int nx = m_channel.nx, ny = m_channel.ny, nz = m_channel.nz;
    const int nl = m_slabs.local_count();
    const auto n = static_cast<std::size_t>(m_lattice.n_cells());
    const double t = static_cast<double>(m_step);
    FlowSample s;
    s.step = m_step;
    s.t_star = t_star();
    s.dpdz_star =
        m_units.body_force0 > 0.0 ? body_force_z(m_step) / m_units.body_force0 : not_a_number;

    // Nodes nearest the axis: the two (or one) middle indices in x and y.
    const auto near_axis = [](int count, int index) {
        return count % 2 == 0 ? (index == count / 2 - 1 || index == count / 2) : index == count / 2;
    };
    // The exact velocity and the role of each cross-section node, shared by the slices.
    const std::size_t n_section = static_cast<std::size_t>(nx) * ny;
    std::vector<double> exact_velocity(n_section, 0.0);
    std::vector<std::uint8_t> role(n_section, 0);
    double exact2_section = 0.0, centre_exact_section = 0.0;
    long n_centre_section = 0;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::size_t sn = static_cast<std::size_t>(j) * nx + i;
            if (m_links.kind[sn] == 0)
                continue;
            const double ue =
                m_exact ? m_exact->velocity(m_channel.node_x(i), m_channel.node_y(j), t) : 0.0;
            exact_velocity[sn] = ue;
            exact2_section += ue * ue;
            role[sn] = 1;
            const bool plates = m_channel.shape == geometry::Shape::plates;
            if (plates ? near_axis(ny, j) : near_axis(nx, i) && near_axis(ny, j)) {
                role[sn] = 2;
                centre_exact_section += ue;
                ++n_centre_section;
            }
        }
    if (m_section_role.size() == 0) {
        m_section_role = DeviceBuffer<std::uint8_t>(role);
        m_section_exact = DeviceBuffer<double>(n_section);
        m_slice_sums =
            DeviceBuffer<double>(lbm::velocity_slice_sum_count * static_cast<std::size_t>(nl));
    }
    m_section_exact.copy_from_host(exact_velocity);
    lbm::velocity_slice_sums(kept_velocity(), static_cast<Index>(n), static_cast<Index>(n_section),
                             nl, m_section_role.data(), m_section_exact.data(),
                             m_slice_sums.data());
    const std::vector<double> sums = m_slice_sums.to_host();
    // Sums per slice (flow, error, centreline), added in global slice order: the same
    // samples on any number of ranks; the largest speed over the slices in order.
    std::vector<double> per_slice(3 * static_cast<std::size_t>(nl), 0.0);
    double umax = 0.0;
    int where[3] = {0, 0, 0};
    for (int k = 1; k <= nl; ++k) {
        const double* slice =
            sums.data() + lbm::velocity_slice_sum_count * static_cast<std::size_t>(k - 1);
        std::copy(slice, slice + 3, per_slice.begin() + 3 * (k - 1));
        if (slice[4] >= 0.0 && !std::isnan(umax) && !(slice[3] <= umax)) {
            umax = slice[3];
            const auto sn = static_cast<int>(slice[4]);
            where[0] = sn % nx;
            where[1] = sn / nx;
            where[2] = m_slabs.local_begin() + k - 1;
        }
    }
    double flow = 0.0, error2 = 0.0, centre = 0.0;
    const std::vector<double> all_slices = m_comm.all_gather(per_slice);
    for (std::size_t q = 0; q < all_slices.size(); q += 3) {
        flow += all_slices[q];
        error2 += all_slices[q + 1];
        centre += all_slices[q + 2];
    }
    const double exact2 = exact2_section * nz, centre_exact = centre_exact_section * nz;
    const long n_centre = n_centre_section * nz;
    // The largest speed over the ranks, and where it is (NaN counted as the largest).
    const std::vector<double> all =
        m_comm.all_gather({std::isnan(umax) ? std::numeric_limits<double>::infinity() : umax,
                           static_cast<double>(where[0]), static_cast<double>(where[1]),
                           static_cast<double>(where[2]), std::isnan(umax) ? 1.0 : 0.0});
    std::size_t best = 0;
    for (std::size_t r = 0; r < all.size(); r += 5)
        if (all[r] > all[best])
            best = r;
    umax = all[best + 4] > 0.0 ? std::nan("") : all[best];
    for (int d = 0; d < 3; ++d)
        s.max_velocity_cell[d] = static_cast<int>(all[best + 1 + d]);
    // Flow rates over the steady exact one; over Vmax times the area where that is 0 or unknown.
    double q0 = m_exact ? m_exact->steady_flow_rate() : 0.0;
    if (q0 == 0.0)
        q0 = m_units.max_velocity * m_channel.area();
    s.flow_rate = flow / nz / q0;
    s.flow_rate_exact = m_exact ? m_exact->flow_rate(t) / q0 : not_a_number;
    s.centreline_velocity = centre / std::max(1L, n_centre) / m_units.max_velocity;
    s.centreline_velocity_exact =
        m_exact ? centre_exact / std::max(1L, n_centre) / m_units.max_velocity : not_a_number;
    s.l2_error = m_exact && exact2 > 0.0 ? std::sqrt(error2 / exact2) : not_a_number;
    s.error_norm = m_exact ? std::sqrt(error2) : not_a_number;
    s.exact_norm = m_exact ? std::sqrt(exact2) : not_a_number;
    s.max_velocity = umax;
    return s;
}

template <class Real>
FlowProfile FluidSimulation<Real>::profile() const
{
    const std::vector<Real> u = velocity_to_host();
    const int nx = m_channel.nx, ny = m_channel.ny, nl = m_slabs.local_count();
    const auto n = static_cast<std::size_t>(m_lattice.n_cells());
    const double t = static_cast<double>(m_step), H = m_channel.half_width;
    const bool tube = m_channel.shape == geometry::Shape::tube;
    const int n_bins = tube ? static_cast<int>(std::ceil(H)) : ny;
    // Bins of the cross-section (the same in every slice); the velocity summed per slice
    // and the slices added in global order: the same profile on any number of ranks.
    std::vector<double> coordinate(n_bins, 0.0), exact(n_bins, 0.0);
    std::vector<long> count(n_bins, 0);
    std::vector<int> bin_of(static_cast<std::size_t>(nx) * ny, -1);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::size_t sn = static_cast<std::size_t>(j) * nx + i;
            if (m_links.kind[sn] == 0)
                continue;
            const double x = m_channel.node_x(i), y = m_channel.node_y(j);
            int bin = j;
            double position = y / H;
            if (tube) {
                const double r = std::hypot(x, y);
                bin = std::min(n_bins - 1, static_cast<int>(r));
                position = r / H;
            } else if (m_channel.shape == geometry::Shape::duct && std::abs(x) > 0.5 + 1e-9) {
                continue; // the duct's profile is the mid-plane column(s)
            }
            bin_of[sn] = bin;
            coordinate[bin] += position;
            exact[bin] += m_exact ? m_exact->velocity(x, y, t) : not_a_number;
            ++count[bin];
        }
    std::vector<double> per_slice(static_cast<std::size_t>(nl) * n_bins, 0.0);
    for (int k = 1; k <= nl; ++k)
        for (std::size_t sn = 0; sn < bin_of.size(); ++sn)
            if (bin_of[sn] >= 0)
                per_slice[static_cast<std::size_t>(k - 1) * n_bins + bin_of[sn]] +=
                    u[2 * n + sn + static_cast<std::size_t>(k) * bin_of.size()];
    std::vector<double> velocity(n_bins, 0.0);
    const std::vector<double> all_slices = m_comm.all_gather(per_slice);
    for (std::size_t q = 0; q < all_slices.size(); ++q)
        velocity[q % n_bins] += all_slices[q];
    const int nz = m_channel.nz;
    FlowProfile p;
    p.t_star = t_star();
    for (int b = 0; b < n_bins; ++b)
        if (count[b] > 0) {
            p.coordinate.push_back(coordinate[b] / count[b]);
            p.velocity.push_back(velocity[b] / (static_cast<double>(count[b]) * nz) /
                                 m_units.max_velocity);
            p.exact.push_back(exact[b] / count[b] / m_units.max_velocity);
        }
    return p;
}

template class FluidSimulation<float>;
template class FluidSimulation<double>;

} // namespace capflow::app
