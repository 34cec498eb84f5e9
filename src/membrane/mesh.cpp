#include "capflow/membrane/mesh.hpp"

#include "capflow/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

namespace capflow::membrane {

namespace {

Vec3 unit(const Vec3& v)
{
    return (1.0 / norm(v)) * v;
}

TriangleMesh icosahedron()
{
    const double p = 0.5 * (1.0 + std::sqrt(5.0));
    TriangleMesh m;
    m.nodes = {{-1, p, 0},  {1, p, 0},  {-1, -p, 0}, {1, -p, 0}, {0, -1, p},  {0, 1, p},
               {0, -1, -p}, {0, 1, -p}, {p, 0, -1},  {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1}};
    for (Vec3& v : m.nodes)
        v = unit(v);
    m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                   {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                   {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                   {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    return m;
}

/// Splits each triangle into four at its edge midpoints (projected on the unit sphere).
TriangleMesh subdivide(const TriangleMesh& coarse)
{
    TriangleMesh fine;
    fine.nodes = coarse.nodes;
    std::map<std::pair<int, int>, int> midpoint;
    const auto middle = [&](int a, int b) {
        const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
        const auto found = midpoint.find(key);
        if (found != midpoint.end())
            return found->second;
        fine.nodes.push_back(unit(coarse.nodes[a] + coarse.nodes[b]));
        const int index = fine.n_nodes() - 1;
        midpoint.emplace(key, index);
        return index;
    };
    for (const auto& t : coarse.triangles) {
        const int ab = middle(t[0], t[1]), bc = middle(t[1], t[2]), ca = middle(t[2], t[0]);
        fine.triangles.push_back({t[0], ab, ca});
        fine.triangles.push_back({t[1], bc, ab});
        fine.triangles.push_back({t[2], ca, bc});
        fine.triangles.push_back({ab, bc, ca});
    }
    return fine;
}

} // namespace

TriangleMesh icosphere(int level, double radius)
{
    if (level < 0 || level > 7)
        throw Error("icosphere: level " + std::to_string(level) + " outside [0, 7]");
    TriangleMesh m = icosahedron();
    for (int l = 0; l < level; ++l)
        m = subdivide(m);
    for (Vec3& v : m.nodes)
        v *= radius;
    return m;
}

TriangleMesh biconcave(int level, double radius)
{
    TriangleMesh m = icosphere(level, 1.0);
    const double c0 = 0.2072, c2 = 2.0026, c4 = -1.1228;
    for (Vec3& v : m.nodes) {
        const double r2 = std::min(v.x * v.x + v.y * v.y, 1.0);
        const double half_thickness = 0.5 * std::sqrt(1.0 - r2) * (c0 + c2 * r2 + c4 * r2 * r2);
        v = {radius * v.x, radius * v.y, radius * std::copysign(half_thickness, v.z)};
    }
    return m;
}

std::vector<Hinge> build_hinges(const TriangleMesh& mesh)
{
    // Directed edge (a, b) of a triangle -> its third node. Each undirected edge of a
    // closed, consistently oriented mesh appears once in each direction.
    std::map<std::pair<int, int>, int> opposite;
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            const std::pair<int, int> edge{t[k], t[(k + 1) % 3]};
            if (!opposite.emplace(edge, t[(k + 2) % 3]).second)
                throw Error("build_hinges: edge used twice in the same direction (orientation)");
        }
    std::vector<Hinge> hinges;
    for (const auto& [edge, c] : opposite) {
        if (edge.first > edge.second)
            continue;
        const auto other = opposite.find({edge.second, edge.first});
        if (other == opposite.end())
            throw Error("build_hinges: the mesh is not closed (an edge has one triangle)");
        hinges.push_back({edge.first, edge.second, c, other->second});
    }
    return hinges;
}

namespace {

template <class Items, class NodesOf>
NodeIncidence incidence(const Items& items, int n_nodes, int slots, NodesOf nodes_of)
{
    NodeIncidence inc;
    inc.offset.assign(n_nodes + 1, 0);
    for (const auto& item : items)
        for (int s = 0; s < slots; ++s)
            ++inc.offset[nodes_of(item, s) + 1];
    for (int i = 0; i < n_nodes; ++i)
        inc.offset[i + 1] += inc.offset[i];
    inc.entries.resize(inc.offset[n_nodes]);
    std::vector<int> fill(inc.offset.begin(), inc.offset.end() - 1);
    for (int e = 0; e < static_cast<int>(items.size()); ++e)
        for (int s = 0; s < slots; ++s)
            inc.entries[fill[nodes_of(items[e], s)]++] = 4 * e + s;
    return inc;
}

} // namespace

NodeIncidence triangle_incidence(const TriangleMesh& mesh)
{
    return incidence(mesh.triangles, mesh.n_nodes(), 3,
                     [](const std::array<int, 3>& t, int s) { return t[s]; });
}

NodeIncidence hinge_incidence(const std::vector<Hinge>& hinges, int n_nodes)
{
    return incidence(hinges, n_nodes, 4, [](const Hinge& h, int s) {
        return s == 0 ? h.a : s == 1 ? h.b : s == 2 ? h.c : h.d;
    });
}

double enclosed_volume(const std::vector<Vec3>& nodes, const TriangleMesh& mesh)
{
    double volume = 0.0;
    for (const auto& t : mesh.triangles)
        volume += dot(nodes[t[0]], cross(nodes[t[1]], nodes[t[2]]));
    return volume / 6.0;
}

double surface_area(const std::vector<Vec3>& nodes, const TriangleMesh& mesh)
{
    double area = 0.0;
    for (const auto& t : mesh.triangles)
        area += norm(cross(nodes[t[1]] - nodes[t[0]], nodes[t[2]] - nodes[t[0]]));
    return 0.5 * area;
}

} // namespace capflow::membrane
