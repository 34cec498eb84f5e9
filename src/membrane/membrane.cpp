#include "capflow/membrane/membrane.hpp"

#include "capflow/core/error.hpp"
#include "capflow/core/launch.hpp"
#include "capflow/membrane/bending.hpp"

#include <string>

namespace capflow::membrane {

namespace {

/// Threads a block for the per-element and per-node kernels of the membrane (GPU): a few
/// thousand threads, each a latency-bound chain of fp64 arithmetic and gathers. In blocks
/// of 64 they spread over four times the multiprocessors that blocks of 256 fill (5120
/// triangles and 7680 hinges: 200 blocks for 132 multiprocessors, not 50), and each warp
/// has more of a multiprocessor's issue slots.
constexpr int membrane_block = 64;

std::vector<int> flat_triangles(const TriangleMesh& mesh)
{
    std::vector<int> flat;
    flat.reserve(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles)
        flat.insert(flat.end(), t.begin(), t.end());
    return flat;
}

std::vector<ReferenceElement> reference_elements_of(const TriangleMesh& mesh)
{
    std::vector<ReferenceElement> elements;
    elements.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles)
        elements.push_back(
            make_reference_element(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]]));
    return elements;
}

std::vector<double> spontaneous_angles(const TriangleMesh& mesh, const std::vector<Hinge>& hinges)
{
    std::vector<double> theta0;
    theta0.reserve(hinges.size());
    for (const Hinge& h : hinges)
        theta0.push_back(
            dihedral_angle(mesh.nodes[h.a], mesh.nodes[h.b], mesh.nodes[h.c], mesh.nodes[h.d]));
    return theta0;
}

/// Entry c of node i's row: at c * n + i (a column per entry, coalesced across nodes).
std::size_t table_index(int c, int i, int n)
{
    return static_cast<std::size_t>(c) * static_cast<std::size_t>(n) + static_cast<std::size_t>(i);
}

/// The triangle incidence as fixed-width rows, in its order (so the gathers add in it).
std::vector<NodeCorner> node_corners(const TriangleMesh& mesh, const NodeIncidence& tri)
{
    const int n = mesh.n_nodes();
    std::vector<NodeCorner> table(static_cast<std::size_t>(max_node_triangles) * n);
    for (int i = 0; i < n; ++i) {
        const int count = tri.offset[i + 1] - tri.offset[i];
        if (count > max_node_triangles)
            throw Error("Membrane: node " + std::to_string(i) + " is a corner of " +
                        std::to_string(count) + " triangles; the node tables hold " +
                        std::to_string(max_node_triangles));
        for (int c = 0; c < count; ++c) {
            const int entry = tri.entries[tri.offset[i] + c];
            const int t = entry / 4, slot = entry % 4;
            const auto& corners = mesh.triangles[t];
            table[table_index(c, i, n)] = {3 * t + slot, corners[(slot + 1) % 3],
                                           corners[(slot + 2) % 3], 1};
        }
        // Padding: the node's first corner's force and the node itself, not used.
        for (int c = count; c < max_node_triangles; ++c)
            table[table_index(c, i, n)] = {table[table_index(0, i, n)].force_slot, i, i, 0};
    }
    return table;
}

/// The hinge incidence as fixed-width rows of 4 h + slot, in its order, padded with
/// -1 - (4 h + slot) of the node's first hinge (-1 - 0 where it is in none).
std::vector<int> node_hinge_slots(const NodeIncidence& hin, int n)
{
    std::vector<int> table(static_cast<std::size_t>(max_node_hinges) * n, -1);
    for (int i = 0; i < n; ++i) {
        const int count = hin.offset[i + 1] - hin.offset[i];
        if (count > max_node_hinges)
            throw Error("Membrane: node " + std::to_string(i) + " is in " + std::to_string(count) +
                        " hinges; the node tables hold " + std::to_string(max_node_hinges));
        for (int c = 0; c < count; ++c)
            table[table_index(c, i, n)] = hin.entries[hin.offset[i] + c];
        const int padding = count > 0 ? -1 - hin.entries[hin.offset[i]] : -1;
        for (int c = count; c < max_node_hinges; ++c)
            table[table_index(c, i, n)] = padding;
    }
    return table;
}

/// Node i's row of a node table (entry c at c * n + i), every entry loaded before any is
/// used: no branch separates the loads, so they are in flight together.
template <class T, int width>
CAPFLOW_HD inline void load_row(const T* table, int n, Index i, T (&row)[width])
{
    CAPFLOW_UNROLL
    for (int c = 0; c < width; ++c)
        row[c] = table[c * n + i];
}

} // namespace

Membrane::Membrane(const TriangleMesh& reference, const MembraneParameters& parameters)
    : m_mesh(reference), m_parameters(parameters), m_elements_host(reference_elements_of(reference))
{
    m_reference_volume = enclosed_volume(m_mesh.nodes, m_mesh);
    m_reference_area = surface_area(m_mesh.nodes, m_mesh);
    if (!(m_reference_volume > 0.0))
        throw Error("Membrane: the reference mesh encloses no positive volume (orientation)");
    const std::vector<Hinge> hinges = build_hinges(m_mesh);
    const NodeIncidence tri = triangle_incidence(m_mesh);
    const NodeIncidence hin = hinge_incidence(hinges, m_mesh.n_nodes());
    m_triangles = DeviceBuffer<int>(flat_triangles(m_mesh));
    m_elements = DeviceBuffer<ReferenceElement>(m_elements_host);
    m_hinges = DeviceBuffer<Hinge>(hinges);
    m_theta0 = DeviceBuffer<double>(spontaneous_angles(m_mesh, hinges));
    m_node_corners = DeviceBuffer<NodeCorner>(node_corners(m_mesh, tri));
    m_node_hinge_slots = DeviceBuffer<int>(node_hinge_slots(hin, m_mesh.n_nodes()));
    m_triangle_force = DeviceBuffer<Vec3>(3 * m_mesh.triangles.size());
    m_hinge_force = DeviceBuffer<Vec3>(4 * hinges.size());
    m_volume_gradient = DeviceBuffer<Vec3>(m_mesh.nodes.size());
    m_projection_sums = DeviceBuffer<ProjectionSums>(1);
}

void Membrane::project_volume(Vec3* x)
{
    const NodeCorner* corners = m_node_corners.data();
    const int n = n_nodes();
    Vec3* gradient = m_volume_gradient.data();
    // The gradient g_i = dV/dx_i, kept for the correction below, and the sums |dV/dx|^2
    // and 6 V in the same pass over the nodes (the reduction calls its term once per
    // node), left on the device (no host round trip). Each triangle's triple product
    // x_a . (x_b x x_c) appears once per corner in sum_i x_i . (6 g_i), so 6 V = 2 sum_i
    // x_i . g_i. Coordinates relative to node 0: V and its gradient do not depend on the
    // origin (a node's one-ring is a closed loop), and near the origin the triple
    // products lose no digits to the capsule's distance from the lattice's corner.
    ProjectionSums* sums = m_projection_sums.data();
    reduce_into(
        n_nodes(), ProjectionSums{0.0, 0.0},
        [=] CAPFLOW_LAMBDA(Index i) {
            const Vec3 origin = x[0];
            Vec3 g;
            // Every entry loaded, then the used ones added.
            NodeCorner corner[max_node_triangles];
            load_row(corners, n, i, corner);
            CAPFLOW_UNROLL
            for (int c = 0; c < max_node_triangles; ++c) {
                const Vec3 term = cross(x[corner[c].j] - origin, x[corner[c].k] - origin);
                if (corner[c].used)
                    g += term;
            }
            g = (1.0 / 6.0) * g;
            gradient[i] = g;
            return ProjectionSums{dot(g, g), 2.0 * dot(x[i] - origin, g)};
        },
        sums);
    const double v0 = m_reference_volume;
    for_each<1, membrane_block>(n_nodes(), [=] CAPFLOW_LAMBDA(Index i) {
        const double step = (v0 - sums->six_volume / 6.0) / sums->gradient_norm2;
        x[i] += step * gradient[i];
    });
}

void Membrane::compute_forces(const Vec3* x, Vec3* force)
{
    const MembraneLaw law = m_parameters.law;
    const int* tri = m_triangles.data();
    const ReferenceElement* ref = m_elements.data();
    Vec3* tri_force = m_triangle_force.data();
    const bool bending = m_parameters.bending_modulus > 0.0;
    const double kb = m_parameters.bending_modulus;
    const Hinge* hinges = m_hinges.data();
    const double* theta0 = m_theta0.data();
    Vec3* hinge_force = m_hinge_force.data();
    // The element forces of the triangles, then those of the hinges, in one launch: the
    // two are independent, and the gather below needs both.
    const Index n_tri = n_triangles();
    const Index n_elements = n_tri + (bending ? static_cast<Index>(m_hinges.size()) : 0);
    for_each<1, membrane_block>(n_elements, [=] CAPFLOW_LAMBDA(Index e) {
        if (e < n_tri) {
            const int i0 = tri[3 * e], i1 = tri[3 * e + 1], i2 = tri[3 * e + 2];
            element_forces(law, ref[e], x[i0], x[i1], x[i2], tri_force + 3 * e);
        } else {
            const Index h = e - n_tri;
            const Hinge g = hinges[h];
            hinge_forces(kb, theta0[h], x[g.a], x[g.b], x[g.c], x[g.d], hinge_force + 4 * h);
        }
    });

    // Volume constraint: F_i = -k_v (V - V0)/V0 dV/dx_i, dV/dx_i = (1/6) sum x_j x x_k
    // over the triangles (i, j, k) around node i.
    const double pressure =
        m_parameters.volume_stiffness > 0.0
            ? -m_parameters.volume_stiffness * (volume(x) - m_reference_volume) / m_reference_volume
            : 0.0;
    const NodeCorner* corners = m_node_corners.data();
    const int* hinge_slots = m_node_hinge_slots.data();
    const int n = n_nodes();
    const bool penalty = pressure != 0.0;
    for_each<1, membrane_block>(n, [=] CAPFLOW_LAMBDA(Index i) {
        // Every entry loaded, then the used ones added in the incidence order: no branch
        // between the loads.
        NodeCorner corner[max_node_triangles];
        load_row(corners, n, i, corner);
        Vec3 sum;
        CAPFLOW_UNROLL
        for (int c = 0; c < max_node_triangles; ++c) {
            const Vec3 f = tri_force[corner[c].force_slot];
            if (corner[c].used)
                sum += f;
        }
        if (bending) {
            int slot[max_node_hinges];
            load_row(hinge_slots, n, i, slot);
            CAPFLOW_UNROLL
            for (int c = 0; c < max_node_hinges; ++c) {
                const Vec3 f = hinge_force[slot[c] >= 0 ? slot[c] : -1 - slot[c]];
                if (slot[c] >= 0)
                    sum += f;
            }
        }
        Vec3 volume_gradient;
        if (penalty)
            for (int c = 0; c < max_node_triangles; ++c)
                if (corner[c].used)
                    volume_gradient += cross(x[corner[c].j], x[corner[c].k]);
        // Without the penalty (pressure 0) its term is +-0: left out.
        force[i] = penalty ? sum + (pressure / 6.0) * volume_gradient : sum;
    });
}

double Membrane::volume(const Vec3* x) const
{
    const int* tri = m_triangles.data();
    return reduce(n_triangles(), 0.0,
                  [=] CAPFLOW_LAMBDA(Index t) {
                      return dot(x[tri[3 * t]], cross(x[tri[3 * t + 1]], x[tri[3 * t + 2]]));
                  }) /
           6.0;
}

MembraneEnergy Membrane::energy(const Vec3* x) const
{
    MembraneEnergy e;
    const MembraneLaw law = m_parameters.law;
    const int* tri = m_triangles.data();
    const ReferenceElement* ref = m_elements.data();
    e.strain = reduce(n_triangles(), 0.0, [=] CAPFLOW_LAMBDA(Index t) {
        const ElementStrain s =
            element_strain(ref[t], x[tri[3 * t]], x[tri[3 * t + 1]], x[tri[3 * t + 2]]);
        return ref[t].area * strain_energy_density(law, s.i1, s.i2);
    });
    if (m_parameters.bending_modulus > 0.0) {
        const double kb = m_parameters.bending_modulus;
        const Hinge* hinges = m_hinges.data();
        const double* theta0 = m_theta0.data();
        e.bending = reduce(static_cast<Index>(m_hinges.size()), 0.0, [=] CAPFLOW_LAMBDA(Index h) {
            const Hinge g = hinges[h];
            return kb *
                   (1.0 - std::cos(dihedral_angle(x[g.a], x[g.b], x[g.c], x[g.d]) - theta0[h]));
        });
    }
    if (m_parameters.volume_stiffness > 0.0) {
        const double dv = volume(x) - m_reference_volume;
        e.volume = 0.5 * m_parameters.volume_stiffness * dv * dv / m_reference_volume;
    }
    return e;
}

} // namespace capflow::membrane
