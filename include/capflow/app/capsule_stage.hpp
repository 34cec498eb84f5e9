#pragma once
/// The capsule stages of a step: interpolate the fluid velocity to the membrane nodes,
/// advance them (no-slip; Euler or the paper's explicit RK4 over the frozen field),
/// compute the membrane forces at the new positions and spread them into the Guo force
/// field for the fluid step that follows.
///
/// Node positions are lattice coordinates (cell (i, j, k) at (i, j, k)), z unwrapped:
/// a capsule that crosses the periodic end keeps a continuous z.

#include "capflow/analysis/capsule_shape.hpp"
#include "capflow/app/fluid_simulation.hpp"
#include "capflow/core/device_buffer.hpp"
#include "capflow/core/stopwatch.hpp"
#include "capflow/ibm/coupling.hpp"
#include "capflow/ibm/force_spreading.hpp"
#include "capflow/membrane/membrane.hpp"

#include <memory>
#include <string>
#include <vector>

namespace capflow::app {

struct CapsuleSample {
    double r_over_R = 0.0; ///< centroid distance from the axis over R (tube, duct); |x|/H plates
    double x_over_R = 0.0, y_over_R = 0.0;
    double z_over_D = 0.0;                       ///< unwrapped axial centroid over D = 2R (2H)
    double d12 = 0.0;                            ///< Taylor parameter of the equivalent ellipsoid
    double d_shear_plane = 0.0;                  ///< Taylor parameter in the y-z plane (shear flow)
    double t_iso_mean = 0.0, t_iso_max = 0.0;    ///< over Gs
    double volume_error = 0.0, area_error = 0.0; ///< relative to the reference shape
};

/// The nodes' bounding box and force bound, reduced at the end of a step (the box is
/// read at the next; defined where the backend is known).
struct PendingNodeSummary;

template <class Real>
class CapsuleStage {
public:
    CapsuleStage(const io::Scene& scene, FluidSimulation<Real>& fluid);
    ~CapsuleStage();
    CapsuleStage(const CapsuleStage&) = delete;
    CapsuleStage& operator=(const CapsuleStage&) = delete;

    /// The coupling part of one step, prepare() then couple(); call before fluid.advance().
    void advance(FluidSimulation<Real>& fluid);
    /// Sets the slices this step's coupling can reach (from the z range the last step
    /// reduced) as the fluid's forced slices.
    void prepare(FluidSimulation<Real>& fluid);
    /// Interpolation, node advance, membrane forces and spreading within the slices
    /// prepare() set: queued in the current stream (on one rank nothing here waits for
    /// the device).
    void couple(FluidSimulation<Real>& fluid);
    CapsuleSample sample() const;
    /// Nodes outside the channel (a capsule pushed through the wall): must stay 0.
    long nodes_outside() const;
    /// The sum of |x - axis| and |F| over the nodes, not finite where any node's
    /// coordinate or force is not: the blow-up watch.
    double largest_value() const;
    /// Stencil cells of the spreading that fell outside the slices this step could reach,
    /// summed over all spreads and ranks: nodes that moved more than a cell in a step
    /// (a blow-up). Must stay 0.
    long spread_contributions_lost() const;

    /// Rank whose slab holds the centre of the nodes' box, from the summary the step's
    /// reach was taken from (every rank holds the same nodes, so all choose the same): it
    /// owns the membrane computation.
    int owner() const;
    const std::vector<std::string>& stages() const { return m_stages; }
    const membrane::Membrane& membrane() const { return m_membrane; }
    std::vector<Vec3> positions() const { return m_x.to_host(); }
    std::vector<Vec3> forces() const { return m_force.to_host(); }
    /// Node velocities of the last step (its first interpolation), for snapshots.
    std::vector<Vec3> node_velocities() const { return m_k[0].to_host(); }
    /// Restores nodes and the forces of the last step (a restart) and spreads the forces
    /// again, so the force field is the one the checkpointed step left.
    void restore(const std::vector<Vec3>& positions, const std::vector<Vec3>& forces,
                 FluidSimulation<Real>& fluid);

    /// How the interpolations and the spreading divide their work over threads (the
    /// same physics; bench times both).
    void set_coupling_layout(ibm::CouplingLayout layout)
    {
        m_layout = layout;
        m_spreading.set_layout(layout);
    }

    /// Marks each stage of couple() on `clock` (null: none), for bench's breakdown of the
    /// chain.
    void set_stage_clock(StageClock* clock) { m_clock = clock; }

private:
    /// Node positions and forces from `root` to every rank.
    void broadcast_from(int root);
    /// Velocity at the nodes x + s k (x if k is null): this rank's cells, summed over
    /// the ranks.
    void interpolate(const Vec3* x, Vec3* u, const Vec3* k = nullptr, double s = 0.0) const;

    io::Scene m_scene;
    io::LatticeUnits m_units;
    geometry::Channel m_channel;
    ibm::LatticeGrid m_grid;
    parallel::Communicator& m_comm;
    parallel::SlabDecomposition m_slabs;
    ibm::DeltaKind m_delta;
    ibm::ForceSpreading<Real> m_spreading;
    ibm::CouplingLayout m_layout = ibm::default_coupling_layout;
    bool m_rk4;
    membrane::Membrane m_membrane;
    double m_axis_x, m_axis_y;
    DeviceBuffer<Vec3> m_x, m_force, m_k[4];
    DeviceBuffer<Real> m_velocity;            ///< 3 n_cells, valid only in the slab being used
    int m_reach_first = 0, m_reach_count = 0; ///< this step's slices (prepare)
    SliceRect m_reach_rect;                   ///< and the part of them the stencils reach
    std::unique_ptr<PendingNodeSummary> m_summary;
    std::vector<std::string> m_stages;
    StageClock* m_clock = nullptr;
};

extern template class CapsuleStage<float>;
extern template class CapsuleStage<double>;

} // namespace capflow::app
