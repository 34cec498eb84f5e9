#pragma once
/// Spreading of the membrane's node forces into the Guo force field (Peskin 2002):
/// f(cell) = sum over nodes of delta(x_cell - X_node) F_node, with the weights of the
/// interpolation (ibm/coupling.hpp), so spreading and interpolation are adjoint.
///
/// A cell is shared by the stencils of many nodes, so the sums are accumulated with
/// atomic adds, and floating-point atomics add in whatever order the threads arrive:
/// the field would change in its last bits from run to run. Here the contributions are
/// rounded to 64-bit fixed point first and added as integers, which is associative, so
/// the field is the same bitwise for any order, thread count or device. The fixed-point
/// unit is a power of two chosen each step from B = sum over nodes of |F|_1, which
/// bounds every cell's sum: unit = 2^(e - 61) with 2^e <= B, so no sum overflows and
/// each contribution is rounded by at most half a unit, B 2^-62 = 2.2e-19 B: one fp64
/// rounding of a cell whose sum is 1/500 of B, and far below fp32's. The technique is
/// that of the fixed-point force accumulation of GPU molecular dynamics (Le Grand,
/// Goetz & Walker, Comput. Phys. Commun. 184, 2013).

#include "capflow/core/device_buffer.hpp"
#include "capflow/core/vec3.hpp"
#include "capflow/ibm/coupling.hpp"
#include "capflow/ibm/delta.hpp"
#include "capflow/ibm/stencil.hpp"

#include <cmath>

namespace capflow::ibm {

/// A node's term of the bound B = sum over nodes of |F|_1.
CAPFLOW_HD inline double force_bound_term(const Vec3& f)
{
    return std::fabs(f.x) + std::fabs(f.y) + std::fabs(f.z);
}

template <class Real>
class ForceSpreading {
public:
    ForceSpreading(DeltaKind kind, const LatticeGrid& grid,
                   CouplingLayout layout = default_coupling_layout);

    void set_layout(CouplingLayout layout) { m_layout = layout; }

    /// Sets the force field (SoA x, y, z of grid.n_cells()) to the spread of the node
    /// forces in the cells of `rect` in the global slices z_first .. z_first + n_z - 1
    /// (mod nz) that this rank holds, and to zero in the region the last spread() wrote.
    /// The region must hold every node's stencil; elsewhere the field is not touched (it
    /// stays zero), and a stencil cell outside it adds nothing and is counted in
    /// lost_contributions(). `bound`, if given, is a backend scalar that holds B for
    /// these forces already (a caller that reduces the nodes anyway saves the reduction
    /// here).
    void spread(const Vec3* x, const Vec3* force, Index n_nodes, int z_first, int n_z,
                const SliceRect& rect, Real* force_field, const double* bound = nullptr);
    /// Stencil cells that fell outside the region in all spreads so far (waits for the
    /// device): non-zero only when nodes moved further in a step than the slices allow,
    /// i.e. a numerical blow-up.
    unsigned long long lost_contributions() const;

private:
    DeltaKind m_kind;
    CouplingLayout m_layout;
    LatticeGrid m_grid;
    DeviceBuffer<unsigned long long> m_sums; ///< fixed-point sums of the slices, zero between calls
    DeviceBuffer<double> m_bound;            ///< B of the current spread
    DeviceBuffer<unsigned long long> m_lost; ///< count of stencil cells outside the region
    int m_last_first = 0, m_last_count = 0;
    SliceRect m_last_rect;
};

extern template class ForceSpreading<float>;
extern template class ForceSpreading<double>;

} // namespace capflow::ibm
