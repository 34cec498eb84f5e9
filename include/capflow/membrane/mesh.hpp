#pragma once
/// Triangulated closed membranes: the icosphere of the paper (an icosahedron
/// subdivided `level` times, nodes projected on the sphere) and the Evans-Fung
/// biconcave red-cell shape; and the connectivity the force assembly needs.

#include "capflow/core/vec3.hpp"

#include <array>
#include <vector>

namespace capflow::membrane {

struct TriangleMesh {
    std::vector<Vec3> nodes;
    /// Node indices, counter-clockwise seen from outside (normals point out).
    std::vector<std::array<int, 3>> triangles;

    int n_nodes() const { return static_cast<int>(nodes.size()); }
    int n_triangles() const { return static_cast<int>(triangles.size()); }
};

/// Icosahedron subdivided `level` times (each triangle into four), nodes on the sphere
/// of the given radius centred at the origin: 20 * 4^level triangles,
/// 10 * 4^level + 2 nodes (level 4: 5120 and 2562).
TriangleMesh icosphere(int level, double radius);

/// The Evans-Fung biconcave shape of a red cell of radius `radius` (the sphere's
/// nodes mapped to z = +-(radius/2) sqrt(1 - r^2) (c0 + c2 r^2 + c4 r^4), r = rho/radius,
/// with Evans & Fung's (1972) coefficients c0 = 0.2072, c2 = 2.0026, c4 = -1.1228).
TriangleMesh biconcave(int level, double radius);

/// An interior edge and the two triangles that share it, for the dihedral bending:
/// edge nodes (a, b), opposite nodes c (in the triangle a, b, c as oriented) and d
/// (in the triangle b, a, d).
struct Hinge {
    int a, b, c, d;
};

/// Every edge of a closed mesh as a hinge; throws if the mesh is not closed and
/// consistently oriented.
std::vector<Hinge> build_hinges(const TriangleMesh& mesh);

/// Per-node lists in compressed rows: for node i, entries [offset[i], offset[i+1]) of
/// `entries` name (item, slot) pairs packed as 4 * item + slot. Used to gather the
/// element and hinge contributions of a node without races, in a fixed order.
struct NodeIncidence {
    std::vector<int> offset;
    std::vector<int> entries;
};

/// Triangle incidence: slot in 0..2 is the node's position in the triangle.
NodeIncidence triangle_incidence(const TriangleMesh& mesh);
/// Hinge incidence: slot 0..3 for a, b, c, d.
NodeIncidence hinge_incidence(const std::vector<Hinge>& hinges, int n_nodes);

/// Enclosed volume and area of a closed mesh.
double enclosed_volume(const std::vector<Vec3>& nodes, const TriangleMesh& mesh);
double surface_area(const std::vector<Vec3>& nodes, const TriangleMesh& mesh);

} // namespace capflow::membrane
