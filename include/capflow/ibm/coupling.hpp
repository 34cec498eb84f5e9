#pragma once
/// Immersed-boundary coupling between membrane nodes and the lattice (Peskin 2002):
/// the velocity of a node is the delta-weighted sum of the lattice velocity around it,
/// and its force is spread back with the same weights into the Guo force field.
/// Because the weights sum to one and have zero first moment, spreading conserves the
/// total force and torque of the nodes (tests/ibm).
///
/// Coordinates are lattice coordinates: cell (i, j, k) is at (i, j, k). z is periodic
/// (nodes carry unwrapped z, cells are taken modulo nz); x is periodic for plates;
/// cells outside the box in x or y are skipped (they are solid: the channel lies inside
/// its box, and a node near the wall only meets solid cells of zero velocity).

#include "capflow/core/vec3.hpp"
#include "capflow/ibm/delta.hpp"

namespace capflow::ibm {

/// The global lattice and the part of it this rank stores: global slices z_begin ..
/// z_begin + nz_local - 1, held at local slices ghost .. ghost + nz_local - 1 of an
/// array of nz_local + 2 ghost slices. Stencil cells of other ranks are skipped: each
/// rank adds its part (the interpolations of all ranks are summed by the caller).
struct LatticeGrid {
    int nx = 1, ny = 1, nz = 1;
    bool periodic_x = false;
    int z_begin = 0;
    int nz_local = -1; ///< -1: the whole lattice
    int ghost = 0;

    CAPFLOW_HD int local_count() const { return nz_local < 0 ? nz : nz_local; }
    CAPFLOW_HD Index n_cells() const
    {
        return static_cast<Index>(nx) * ny * (local_count() + 2 * ghost);
    }
    /// Local slice of global slice z (any integer, wrapped), or -1 if not held here.
    CAPFLOW_HD int local_slice(int z) const
    {
        int k = z % nz;
        k += k < 0 ? nz : 0;
        const int local = k - z_begin;
        return local >= 0 && local < local_count() ? local + ghost : -1;
    }
};

/// u[node] = sum over the stencil of delta * velocity (velocity: SoA x, y, z of n cells).
template <class Real>
void interpolate_velocity(DeltaKind kind, const LatticeGrid& grid, const Real* velocity,
                          const Vec3* x, Vec3* u, Index n_nodes);

/// force_field += sum over nodes of delta * F[node] (atomic adds: a cell is shared by
/// the stencils of several nodes).
template <class Real>
void spread_forces(DeltaKind kind, const LatticeGrid& grid, const Vec3* x, const Vec3* force,
                   Index n_nodes, Real* force_field);

/// Zeroes the three components of the field in the global slices z_first .. z_first +
/// n_z - 1 (modulo nz) that this rank holds.
template <class Real>
void clear_slices(const LatticeGrid& grid, int z_first, int n_z, Real* field);

} // namespace capflow::ibm
