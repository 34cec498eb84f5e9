#pragma once
/// A fluid-only Simulation assembled from a scene: only the stages the scene calls
/// for are built, and the fused kernel is chosen once here.
///
/// One step: body force F(t) of the drive -> fused pull-stream + collide with the
/// wall rule -> swap. Diagnostics read the moments at sample times only.

#include "capflow/analysis/exact_flow.hpp"
#include "capflow/core/device_buffer.hpp"
#include "capflow/core/stream.hpp"
#include "capflow/geometry/wall_links.hpp"
#include "capflow/io/scene.hpp"
#include "capflow/io/units.hpp"
#include "capflow/lbm/fluid_kernels.hpp"
#include "capflow/parallel/communicator.hpp"
#include "capflow/parallel/decomposition.hpp"
#include "capflow/parallel/halo_exchange.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace capflow::app {

/// Observables of one sample (lattice units unless stated).
struct FlowSample {
    long step = 0;
    double t_star = 0.0;
    double dpdz_star = 0.0;           ///< F(t)/F0 = 1 + A sin(omega t)
    double flow_rate = 0.0;           ///< over the steady exact flow rate
    double flow_rate_exact = 0.0;     ///< idem, exact; NaN without an exact solution
    double centreline_velocity = 0.0; ///< over Vmax, mean of the nodes nearest the axis
    double centreline_velocity_exact = 0.0;
    double l2_error = 0.0;     ///< |u - u_exact| / |u_exact| over fluid nodes; NaN without one
    double error_norm = 0.0;   ///< |u - u_exact| (discrete L2 over fluid nodes)
    double exact_norm = 0.0;   ///< |u_exact|
    double max_velocity = 0.0; ///< largest |u| on the lattice (blow-up watch)
    int max_velocity_cell[3] = {0, 0, 0}; ///< where (global i, j, k); NaN counts as largest
};

/// The u_z profile across the channel: tube azimuthally binned by r, plates along y,
/// duct along y on the mid-plane; averaged along z. Exact values averaged the same way.
struct FlowProfile {
    double t_star = 0.0;
    std::vector<double> coordinate; ///< r/R (tube) or y/H (plates, duct)
    std::vector<double> velocity;   ///< u_z / Vmax
    std::vector<double> exact;      ///< exact u_z / Vmax (NaN without one)
};

template <class Real>
class FluidSimulation {
public:
    /// generic_kernel = true runs the kernel that carries every option (for the cost check).
    /// The channel is split along z over the ranks of `comm` (one slab each).
    explicit FluidSimulation(const io::Scene& scene, bool generic_kernel = false,
                             parallel::Communicator comm = parallel::Communicator::world());

    FluidSimulation(const FluidSimulation&) = delete;
    FluidSimulation(FluidSimulation&&) = delete; // the halo exchange refers to m_comm

    void advance();
    /// One step whose force field `coupling` fills first, the coupling run beside the
    /// slices it does not force: call set_forced_slices() before. The unforced slices are
    /// queued, then the coupling in a high-priority stream of its own, and the forced
    /// slices wait for it; the result is that of coupling() and advance() (the unforced
    /// kernel reads neither the force field nor what the coupling writes). On several
    /// ranks the host blocks in the coupling's exchanges while the queued slices run; the
    /// slab's faces go first and their halo travels meanwhile, unless a face is forced.
    void advance_with_coupling(const std::function<void()>& coupling);
    /// The halo exchange alone (start and finish) on the current populations: refreshes
    /// the ghosts with what they already hold; for timing the exchange.
    void exchange_halo();
    long step() const { return m_step; }
    double t_star() const { return m_step / m_units.steps_per_t_star; }

    FlowSample sample() const;
    FlowProfile profile() const;

    const io::LatticeUnits& units() const { return m_units; }
    const geometry::Channel& channel() const { return m_channel; }
    const std::optional<analysis::ExactFlow>& exact() const { return m_exact; }
    const parallel::SlabDecomposition& slabs() const { return m_slabs; }
    parallel::Communicator& communicator() { return m_comm; }
    const parallel::Communicator& communicator() const { return m_comm; }
    /// Bytes of populations this rank sends per step (halo).
    double halo_bytes() const;
    /// Fluid cells of the whole lattice (the MLUPS denominator).
    long n_fluid_cells() const { return m_n_fluid_slice * m_channel.nz; }
    long n_boundary_cells() const { return m_n_boundary_slice * m_channel.nz; }
    long n_links() const { return m_n_links_slice * m_channel.nz; }
    /// The active stages, in the order a step runs them.
    const std::vector<std::string>& stages() const { return m_stages; }
    /// Steps between two mass corrections (wall rules that do not conserve mass: the
    /// linear Bouzidi rule on curved walls leaks mass at O(|u| s) per link; Bao, Yuan &
    /// Schaefer 2008, doi:10.1016/j.jcp.2007.12.007, discuss the loss).
    static constexpr long mass_correction_interval = 64;
    /// u (SoA x, y, z) of every local cell (ghost slices included) at the current time.
    std::vector<Real> velocity_to_host() const;
    /// rho - 1 and u of every local cell (ghosts included), for snapshots.
    void moments_to_host(std::vector<Real>& density_deviation, std::vector<Real>& velocity) const;
    /// The post-collision populations of this rank's slab, without ghosts (checks).
    std::vector<Real> slab_populations() const;
    /// Restores a state written by slab_populations() at `step` (a restart): the ghosts
    /// are refilled by a halo exchange.
    void restore(const std::vector<Real>& slab, long step, double target_mass);
    double target_mass() const { return m_target_mass; }
    /// u of the cells of `rect` in global slices z_first .. z_first + n_z - 1 (mod nz)
    /// that this rank holds, into a backend array of 3 local cells (ghosts included) in
    /// the local layout (the immersed boundary's interpolation source).
    void velocity_in_slices(int z_first, int n_z, const SliceRect& rect, Real* velocity) const;
    /// Which threads the fused step launches (bench compares them; the results are the
    /// same bitwise).
    void set_cell_launch(lbm::CellLaunch launch) { m_lattice.set_cell_launch(launch); }
    /// Where the wall rules run: in the fused step or in a pass before it (bench compares
    /// them; the results are the same bitwise).
    void set_wall_stage(lbm::WallStage stage) { m_lattice.set_wall_stage(stage); }
    /// The per-cell force field (3 n_cells, SoA), present when the scene has a capsule.
    Real* force_field() { return m_lattice.force_field(); }
    /// The global slices z_first .. z_first + n_z - 1 (mod nz) outside which the force
    /// field is zero: only they read it in the fused step (all slices until set).
    void set_forced_slices(int z_first, int n_z);
    /// Whether local slice `local` (1 .. local_count) reads the force field.
    bool slice_forced(int local) const;
    /// Uniform body force along z at a step (the drive).
    double body_force_z(long step) const;

private:
    double total_mass() const;
    /// Every local cell's velocity (SoA) at this step, computed into the kept arrays.
    const Real* kept_velocity() const;
    enum class Slices { all, forced, unforced };
    /// The fused step over those of local slices first_local .. first_local + n_local - 1
    /// that `which` selects.
    void stream_collide(int first_local, int n_local, Slices which = Slices::all);
    /// Before the fused step, where the wall rules run apart from it: the wall pass over
    /// the local slices.
    void wall_pass();
    /// After the local slices: the halo, the swap, the step count and mass correction.
    void finish_step();

    parallel::Communicator m_comm;
    io::Scene m_scene;
    io::LatticeUnits m_units;
    geometry::Channel m_channel;
    parallel::SlabDecomposition m_slabs;
    std::optional<analysis::ExactFlow> m_exact;
    geometry::WallLinks m_links;
    long m_n_fluid_slice = 0, m_n_boundary_slice = 0, m_n_links_slice = 0;
    lbm::Lattice<Real> m_lattice;
    /// The halo moves the populations as they are stored (Lattice::format).
    using Halo = std::variant<parallel::HaloExchange<Real>, parallel::HaloExchange<lbm::Fp16s>>;
    enum class Populations { current, next };
    static Halo make_halo(parallel::Communicator& comm, const parallel::SlabDecomposition& slabs,
                          const lbm::Lattice<Real>& lattice);
    /// f(halo, populations) with the halo and the populations of its stored type.
    template <class F>
    void with_halo(Populations which, F f);
    void start_halo(Populations which);
    void finish_halo(Populations which);

    Halo m_halo;
    lbm::StepInputs<Real> m_inputs;
    lbm::StreamCollideFn<Real> m_stream_collide;          ///< reads the force field if any
    lbm::StreamCollideFn<Real> m_stream_collide_unforced; ///< the same without it
    int m_forced_first = 0, m_forced_count = 0;
    std::unique_ptr<Stream> m_coupling_stream; ///< made at the first coupled step
    StreamEvent m_fluid_ready, m_coupled;
    std::vector<std::string> m_stages;
    /// sample()'s and profile()'s device arrays, made at their first use and kept: every
    /// cell's moments, each section node's role (0 solid, 1 fluid, 2 fluid on the axis)
    /// and exact velocity, and the sums of each local slice. A fresh array of every cell's
    /// velocity each sample, copied to the host and summed there, cost a Fig. 5 run 9 % of
    /// its wall time (docs/performance.md, twenty-eighth session).
    mutable DeviceBuffer<Real> m_sample_density, m_sample_velocity;
    mutable DeviceBuffer<std::uint8_t> m_section_role;
    mutable DeviceBuffer<double> m_section_exact, m_slice_sums;
    bool m_mass_correction = false;
    double m_target_mass = 0.0; ///< total rho - 1 over fluid cells held by the correction
    long m_step = 0;
};

extern template class FluidSimulation<float>;
extern template class FluidSimulation<double>;

} // namespace capflow::app
