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
/// stencil in one loop, its weights computed once per dimension. per_stencil_cell: a
/// group of group_lanes threads per node, each taking two of the 64 cells of the stencil
/// box. per_node is the default on both backends: on the CPU it costs 2.3x less, and on
/// the H100 (docs/performance.md, tenth session) its chain is shorter too (0.073 against
/// 0.089 ms for the Fig. 5 capsule in fp32) and, on ~10 of 132 multiprocessors, runs
/// beside the unforced fluid slices instead of taking the card from them: the step is
/// 12 % (fp32) and 7 % (fp64) faster per node. Interpolated velocities differ between
/// the two by the order of the sum (round-off); spread forces are bitwise the same
/// (integer sums). `capflow bench --scene` times both.
enum class CouplingLayout { per_node, per_stencil_cell };

inline constexpr CouplingLayout default_coupling_layout = CouplingLayout::per_node;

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

/// The last stage of the node advance in the same pass, for a velocity field that is
/// the whole interpolation (one rank): u = the velocity at x + k3 and x += (k1 + 2 k2 +
/// 2 k3 + u)/6 (RK4), or, with k1 null, u = the velocity at x and x += u (Euler). Each
/// node reads and moves only its own position, so nothing waits for the other nodes.
template <class Real>
void interpolate_and_advance(DeltaKind kind, const LatticeGrid& grid, const Real* velocity, Vec3* x,
                             Vec3* u, Index n_nodes, const Vec3* k1 = nullptr,
                             const Vec3* k2 = nullptr, const Vec3* k3 = nullptr,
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
