#pragma once
/// The fluid stages on a Lattice: the fused pull-stream + collide step, the moments
/// for output, and the initial state. The fused step is a template over
/// (collision, wall rule, force field) instantiated once per combination in
/// src/lbm/stream_collide_*.cpp and chosen at setup by select_stream_collide.

#include "capflow/core/slice_rect.hpp"
#include "capflow/lbm/kernels/collision.hpp"
#include "capflow/lbm/kernels/population_access.hpp"
#include "capflow/lbm/lattice.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace capflow::lbm {

/// What one step needs beyond the lattice: rates and the uniform body force at t.
template <class Real>
struct StepInputs {
    CollisionRates<Real> rates;
    WallRuleKind wall_rule = WallRuleKind::bounce_back;
    Real body_force[3] = {0, 0, 0};
    /// fp16s's stochastic rounding (population_format.hpp): the step being taken, and the
    /// slice of the whole channel that local slice 0 is (-1 for the first rank's ghost).
    std::uint32_t rounding_step = 0;
    std::int64_t rounding_z_offset = 0;
};

/// One fused step over the slices first_slice .. first_slice + n_slices - 1: reads
/// populations(), writes next_populations(); the caller swaps. Splitting the slices
/// lets a rank compute its faces first and its interior while the halo travels.
template <class Real>
using StreamCollideFn = void (*)(Lattice<Real>&, const StepInputs<Real>&, Index first_slice,
                                 Index n_slices);

/// The specialised kernel for the scene's choices; generic = true returns the single
/// kernel that decides collision, wall rule and force field per cell at run time. hint:
/// the populations' cache hint; evict_first only without the force field, in fp32
/// arithmetic, and not for the generic kernel; only 16-bit populations take it, fp32 ones
/// load and store plainly with it (population_access.hpp says why).
template <class Real>
StreamCollideFn<Real> select_stream_collide(CollisionKind collision, WallRuleKind wall,
                                            bool with_force_field, bool generic = false,
                                            CacheHint hint = CacheHint::keep);

/// Name of the kernel select_stream_collide returns, for logs and summaries.
std::string stream_collide_name(CollisionKind collision, WallRuleKind wall, bool with_force_field,
                                bool generic);

/// The wall pass (WallStage::separate), to run before the fused step of the same slices:
/// what every cut link of slices first_slice .. first_slice + n_slices - 1 brings in
/// under `wall`, from populations(), into the lattice's wall_incoming().
template <class Real>
void compute_wall_incoming(Lattice<Real>& lattice, WallRuleKind wall, Index first_slice,
                           Index n_slices);

/// Density deviation and velocity of every cell at the lattice's current time
/// (the pull of the stored post-collision values), with the half-force correction.
/// Solid cells get zeros. Output arrays: rho - 1 and u (SoA x, y, z), n_cells each.
template <class Real>
void compute_moments(const Lattice<Real>& lattice, WallRuleKind wall, const Real* body_force,
                     Real* density_deviation, Real* velocity);

/// Velocity (with the half-force correction) of the cells of `rect` in the slices
/// z_first .. z_first + n_z - 1 (modulo nz) only: what the immersed boundary interpolates
/// from. velocity: SoA x, y, z of n_cells each; other cells are left as they are.
template <class Real>
void compute_velocity_slices(const Lattice<Real>& lattice, WallRuleKind wall,
                             const Real* body_force, int z_first, int n_z, const SliceRect& rect,
                             Real* velocity);

/// What velocity_slice_sums() writes for each slice, in this order.
constexpr int velocity_slice_sum_count = 5;

/// For each local slice k = 1 .. n_slices of `velocity` (SoA x, y, z of n_cells each), over
/// the section nodes whose role is not 0 (0 solid, 1 fluid, 2 fluid on the axis), in the
/// order of the section: the sums of u_z, of |u - u_exact|^2 (u_exact = (0, 0,
/// section_exact)) and of u_z on the axis nodes; the largest speed and the section node
/// that first holds it (a NaN first, and then for good, so that a blow-up is located where
/// it starts; -1 where every speed is 0). One thread a slice sums in that order with
/// unfused operations: the same bits on every backend as a host loop gives.
template <class Real>
void velocity_slice_sums(const Real* velocity, Index n_cells, Index n_section, int n_slices,
                         const std::uint8_t* section_role, const double* section_exact,
                         double* sums);

/// Sets every cell to equilibrium at rho = 1 with the velocity (0, 0, uz_slice) that
/// is given per slice node (nx * ny values, the same for every z); uz is reduced by
/// half the body force so that the first moments return uz itself.
template <class Real>
void initialise_equilibrium(Lattice<Real>& lattice, const DeviceBuffer<Real>& uz_slice,
                            const Real* body_force);

/// Sum of rho - 1 over the fluid cells of each slice first_slice .. + n_slices - 1 (the
/// post-collision populations, with the lattice's pending density shift). A slice's sum is computed
/// in an order that does not depend on the other slices, so the total over the channel, added slice
/// by slice in global order, is the same bitwise on any number of ranks.
template <class Real>
std::vector<double> slice_density_deviation(const Lattice<Real>& lattice, Index first_slice,
                                            Index n_slices);

} // namespace capflow::lbm
