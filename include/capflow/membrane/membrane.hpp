#pragma once
/// One capsule membrane on the backend: reference state, connectivity, and the nodal
/// forces of strain (FEM), bending (hinges) and the volume constraint.
///
/// Assembly is race-free and deterministic: every triangle and hinge writes its own
/// per-node contributions, then each node gathers those of its triangles and hinges in
/// a fixed order (compressed incidence lists). No atomics, the same sum on CPU and GPU.

#include "capflow/core/device_buffer.hpp"
#include "capflow/core/vec3.hpp"
#include "capflow/membrane/constitutive.hpp"
#include "capflow/membrane/element.hpp"
#include "capflow/membrane/mesh.hpp"

#include <vector>

namespace capflow::membrane {

struct MembraneParameters {
    MembraneLaw law;
    double bending_modulus = 0.0;  ///< k_b (energy); 0: no bending stage
    double volume_stiffness = 0.0; ///< k_v (pressure): E_v = k_v (V - V0)^2 / (2 V0); 0: none
};

/// Energy parts of a configuration (tests, diagnostics).
struct MembraneEnergy {
    double strain = 0.0, bending = 0.0, volume = 0.0;
    double total() const { return strain + bending + volume; }
};

/// The two sums of the volume projection, reduced together (a monoid under +).
struct ProjectionSums {
    double gradient_norm2; ///< |dV/dx|^2
    double six_volume;     ///< 6 V
    CAPFLOW_HD ProjectionSums operator+(const ProjectionSums& o) const
    {
        return {gradient_norm2 + o.gradient_norm2, six_volume + o.six_volume};
    }
};

/// The step of the volume projection's Newton update x_i += d dV/dx_i from its sums:
/// d = (V0 - V) / sum |dV/dx_i|^2.
CAPFLOW_HD inline double projection_step(const ProjectionSums& s, double reference_volume)
{
    return (reference_volume - s.six_volume / 6.0) / s.gradient_norm2;
}

/// A node's position and total force, as the node half of the force computation leaves them.
struct NodeState {
    Vec3 x, force;
};

/// The node half of the force computation (Membrane::start_forces): node i's force,
/// gathered from the element forces of its triangles and hinges in a fixed order, plus the
/// volume penalty's, written to force[i]. Where the volume projection is pending, node i
/// is moved onto the projected position first (x_i += d dV/dx_i, written to x), as the
/// element kernel read it. Called once per node after the element kernel: by a for_each,
/// or as the term of a reduction over the nodes, which then needs no kernel of its own.
struct NodeForceGather {
    const int* triangles;
    const int *triangle_offset, *triangle_entries, *hinge_offset, *hinge_entries;
    const Vec3 *triangle_force, *hinge_force;
    bool bending;
    double pressure; ///< -k_v (V - V0) / V0 of the volume penalty; 0: none
    const Vec3* x;
    Vec3* force;
    /// The pending projection (null: none): the positions it moves (x's own storage), dV/dx_i
    /// per node and the sums of its step.
    Vec3* projected_x;
    const Vec3* volume_gradient;
    const ProjectionSums* projection_sums;
    double reference_volume;

    CAPFLOW_HD NodeState operator()(Index i) const
    {
        Vec3 xi = x[i];
        if (projected_x != nullptr) {
            xi = xi + projection_step(*projection_sums, reference_volume) * volume_gradient[i];
            projected_x[i] = xi;
        }
        Vec3 sum;
        Vec3 gradient;
        for (int e = triangle_offset[i]; e < triangle_offset[i + 1]; ++e) {
            const int t = triangle_entries[e] / 4, slot = triangle_entries[e] % 4;
            sum += triangle_force[3 * t + slot];
            // Read only with the penalty, which never runs with a pending projection: the
            // neighbours' positions may be moving in this pass.
            if (pressure != 0.0)
                gradient += cross(x[triangles[3 * t + (slot + 1) % 3]],
                                  x[triangles[3 * t + (slot + 2) % 3]]);
        }
        if (bending)
            for (int e = hinge_offset[i]; e < hinge_offset[i + 1]; ++e)
                sum += hinge_force[4 * (hinge_entries[e] / 4) + hinge_entries[e] % 4];
        const Vec3 f = sum + (pressure / 6.0) * gradient;
        force[i] = f;
        return {xi, f};
    }
};

class Membrane {
public:
    /// The mesh as given is the stress-free reference shape.
    Membrane(const TriangleMesh& reference, const MembraneParameters& parameters);

    int n_nodes() const { return m_mesh.n_nodes(); }
    int n_triangles() const { return m_mesh.n_triangles(); }
    const TriangleMesh& mesh() const { return m_mesh; }
    const MembraneParameters& parameters() const { return m_parameters; }
    double reference_volume() const { return m_reference_volume; }
    double reference_area() const { return m_reference_area; }

    /// Forces on every node (backend arrays of n_nodes) at positions x.
    void compute_forces(const Vec3* x, Vec3* force);
    /// The element half of compute_forces, queued; returns the node half, which the caller
    /// runs once per node before force is read. With `project`, the volume projection
    /// (project_volume) comes first: its sums are reduced here, the element kernel reads
    /// each corner at its projected position, and the node half moves x there. Two kernels
    /// fewer in the chain than project_volume then compute_forces, and the same forces and
    /// positions bitwise. With the volume penalty on as well (whose gather reads the
    /// neighbours' positions), the projection is applied here instead, in a pass of its own.
    NodeForceGather start_forces(Vec3* x, Vec3* force, bool project);
    /// The two parts of start_forces (public: a CUDA extended lambda's enclosing function
    /// cannot be private). Queues the reduction of the projection's sums at x into
    /// m_projection_sums, keeping dV/dx_i in m_volume_gradient.
    void start_projection_sums(const Vec3* x);
    /// Queues the triangle and hinge element forces at x, each corner read at x_i + d dV/dx_i
    /// where `projected` (the sums of start_projection_sums).
    void queue_element_forces(const Vec3* x, bool projected);
    /// Restores the reference volume by one Newton step along the volume gradient:
    /// x_i += d dV/dx_i with d = (V0 - V) / sum |dV/dx_i|^2, which leaves a residual of
    /// second order in (V - V0) (below 1e-12 relative for the leaks of one step).
    /// Counters the slow leakage of the immersed boundary through the membrane
    /// (the role of the volume constraint of Freund 2007 in the paper).
    void project_volume(Vec3* x);
    /// Enclosed volume at positions x (backend array); deterministic reduction.
    double volume(const Vec3* x) const;
    /// Energy of the configuration x (backend array).
    MembraneEnergy energy(const Vec3* x) const;

    /// Host-side per-element data for diagnostics.
    const std::vector<ReferenceElement>& reference_elements() const { return m_elements_host; }

private:
    /// The node half at x, with the volume penalty's pressure evaluated here; moving
    /// projected_x (x's storage, or null: no pending projection).
    NodeForceGather node_gather(const Vec3* x, Vec3* force, Vec3* projected_x) const;

    TriangleMesh m_mesh;
    MembraneParameters m_parameters;
    std::vector<ReferenceElement> m_elements_host;
    double m_reference_volume = 0.0, m_reference_area = 0.0;

    DeviceBuffer<int> m_triangles;             ///< 3 per triangle
    DeviceBuffer<ReferenceElement> m_elements; ///< per triangle
    DeviceBuffer<Hinge> m_hinges;
    DeviceBuffer<double> m_theta0; ///< spontaneous angle per hinge
    DeviceBuffer<int> m_triangle_offset, m_triangle_entries;
    DeviceBuffer<int> m_hinge_offset, m_hinge_entries;
    DeviceBuffer<Vec3> m_triangle_force;            ///< 3 per triangle (slot order)
    DeviceBuffer<Vec3> m_hinge_force;               ///< 4 per hinge
    DeviceBuffer<Vec3> m_volume_gradient;           ///< per node
    DeviceBuffer<ProjectionSums> m_projection_sums; ///< of project_volume
};

} // namespace capflow::membrane
