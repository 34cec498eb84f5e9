#pragma once
/// One capsule membrane on the backend: reference state, connectivity, and the nodal
/// forces of strain (FEM), bending (hinges) and the volume constraint.
///
/// Assembly is race-free and deterministic: every triangle and hinge writes its own
/// per-node contributions, then each node gathers those of its triangles and hinges in
/// a fixed order (the incidence lists' order, kept in fixed-width node tables). No
/// atomics, the same sum on CPU and GPU.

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
/// A node's corner of one of its triangles, an entry of the node tables: where the
/// triangle's force on the node is kept (3 t + slot) and the triangle's two other
/// corners, in its order (j follows the node, k follows j). An entry that pads a row has
/// used = 0 and valid indices (the node's own), so that a gather loads every entry
/// unconditionally and only adds the used ones.
struct alignas(16) NodeCorner {
    int force_slot, j, k, used;
};

/// Widths of the node tables: the triangles around a node, and the hinges it is in (as
/// an edge's end or a wing: twice its valence). The icosphere's and the biconcave
/// mesh's nodes have 5 or 6 triangles, 10 or 12 hinges.
inline constexpr int max_node_triangles = 8;
inline constexpr int max_node_hinges = 16;

struct ProjectionSums {
    double gradient_norm2; ///< |dV/dx|^2
    double six_volume;     ///< 6 V
    CAPFLOW_HD ProjectionSums operator+(const ProjectionSums& o) const
    {
        return {gradient_norm2 + o.gradient_norm2, six_volume + o.six_volume};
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
    TriangleMesh m_mesh;
    MembraneParameters m_parameters;
    std::vector<ReferenceElement> m_elements_host;
    double m_reference_volume = 0.0, m_reference_area = 0.0;

    DeviceBuffer<int> m_triangles;             ///< 3 per triangle
    DeviceBuffer<ReferenceElement> m_elements; ///< per triangle
    DeviceBuffer<Hinge> m_hinges;
    DeviceBuffer<double> m_theta0; ///< spontaneous angle per hinge
    /// Node tables, column after column (entry c of node i at c * n_nodes + i), so that
    /// a node's gather issues all its loads at once instead of following a compressed
    /// row entry by entry (a chain of dependent loads beside the fluid).
    DeviceBuffer<NodeCorner> m_node_corners;        ///< max_node_triangles per node
    DeviceBuffer<int> m_node_hinge_slots;           ///< 4 h + slot, or -1; max_node_hinges per node
    DeviceBuffer<Vec3> m_triangle_force;            ///< 3 per triangle (slot order)
    DeviceBuffer<Vec3> m_hinge_force;               ///< 4 per hinge
    DeviceBuffer<Vec3> m_volume_gradient;           ///< per node
    DeviceBuffer<ProjectionSums> m_projection_sums; ///< of project_volume
};

} // namespace capflow::membrane
