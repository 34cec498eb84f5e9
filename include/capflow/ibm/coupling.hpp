#pragma once
/// Immersed-boundary coupling between membrane nodes and the lattice (Peskin 2002):
/// the velocity of a node is the delta-weighted sum of the lattice velocity around it,
/// and its force is spread back with the same weights into the Guo force field
/// (ForceSpreading, ibm/force_spreading.hpp).
/// Because the weights sum to one and have zero first moment, spreading conserves the
/// total force and torque of the nodes (tests/ibm).
///
/// Coordinates are lattice coordinates: cell (i, j, k) is at (i, j, k). z is periodic
/// (nodes carry unwrapped z, cells are taken modulo nz); x is periodic for plates;
/// cells outside the box in x or y are skipped (they are solid: the channel lies inside
/// its box, and a node near the wall only meets solid cells of zero velocity).

#include "capflow/core/slice_rect.hpp"
#include "capflow/core/vec3.hpp"
#include "capflow/ibm/delta.hpp"
#include "capflow/ibm/stencil.hpp"

namespace capflow::ibm {

/// How a coupling kernel divides its work over threads. per_node: a node's whole
/// stencil in one loop, its weights computed once per dimension (the CPU's choice: it
/// costs 2.3x less there). per_stencil_cell: a group of group_lanes threads per node,
/// each taking two of the 64 cells of the stencil box (the GPU's). On the GPU a warp of
/// per-node threads holds 32 neighbouring nodes, whose stencils share cells: their
/// spreading atomics meet on the same addresses in the same instruction and are
/// serialised, while the 32 threads of a stencil-cell group add to 32 different cells.
/// Measured (docs/performance.md, eleventh session, H200, Fig. 5 capsule, fp32): the step
/// per node 0.297 ms against 0.198 per stencil cell, each timed first from the coupled
/// state (two binaries, the same coupling code); the tenth session's opposite result
/// timed per node second, after the stages timed alone had moved and deformed the capsule
/// in a frozen flow. Interpolated
/// velocities differ between the two by the order of the sum (round-off); spread forces
/// are bitwise the same (integer sums). `capflow bench --scene` times both.
enum class CouplingLayout { per_node, per_stencil_cell };

#if defined(CAPFLOW_USE_CUDA)
inline constexpr CouplingLayout default_coupling_layout = CouplingLayout::per_stencil_cell;
#else
inline constexpr CouplingLayout default_coupling_layout = CouplingLayout::per_node;
#endif

inline const char* to_string(CouplingLayout layout)
{
    return layout == CouplingLayout::per_node ? "per node" : "per stencil cell";
}

/// u[node] = sum over the stencil of delta * velocity (velocity: SoA x, y, z of n cells),
/// at the positions x[node] + s k[node] (an explicit Runge-Kutta stage; x alone when k is
/// null), so that a stage's trial positions need no pass of their own.
template <class Real>
void interpolate_velocity(DeltaKind kind, const LatticeGrid& grid, const Real* velocity,
                          const Vec3* x, Vec3* u, Index n_nodes, const Vec3* k = nullptr,
                          double s = 0.0, CouplingLayout layout = default_coupling_layout);

/// The explicit Euler advance of the nodes in the same pass, for a velocity field that is
/// the whole interpolation (one rank): u = the velocity at x, and x += u. Each node reads
/// and moves only its own position, so nothing waits for the other nodes.
template <class Real>
void interpolate_and_advance(DeltaKind kind, const LatticeGrid& grid, const Real* velocity, Vec3* x,
                             Vec3* u, Index n_nodes,
                             CouplingLayout layout = default_coupling_layout);

/// A whole RK4 step of the nodes in a velocity field that is the whole interpolation (one
/// rank) and stays fixed over the step, in one pass: u = k1 = the velocity at x, k2 at
/// x + k1/2, k3 at x + k2/2, k4 at x + k3 (as interpolate_velocity's stages), and x +=
/// (k1 + 2 k2 + 2 k3 + k4)/6, the same bits as four interpolate_velocity calls and that
/// update. Each node's stages wait only for that node's own sums, so one kernel does what
/// four in a row did.
template <class Real>
void interpolate_rk4_and_advance(DeltaKind kind, const LatticeGrid& grid, const Real* velocity,
                                 Vec3* x, Vec3* u, Index n_nodes,
                                 CouplingLayout layout = default_coupling_layout);

/// Zeroes the three components of the field in the cells of `rect` in the global slices
/// z_first .. z_first + n_z - 1 (modulo nz) that this rank holds.
template <class Real>
void clear_region(const LatticeGrid& grid, int z_first, int n_z, const SliceRect& rect,
                  Real* field);

/// The same for the whole cross-section.
template <class Real>
void clear_slices(const LatticeGrid& grid, int z_first, int n_z, Real* field);

} // namespace capflow::ibm
