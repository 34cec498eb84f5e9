// Icosphere and biconcave meshes: counts, closure, orientation, volume and area.
#include "capflow/membrane/mesh.hpp"
#include "capflow/membrane/mesh_ordering.hpp"

#include <algorithm>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace capflow::membrane {
namespace {

TEST(Mesh, IcosphereCountsAndClosure)
{
    for (int level = 0; level <= 5; ++level) {
        const TriangleMesh m = icosphere(level, 1.0);
        const int f = 20 << (2 * level);
        EXPECT_EQ(m.n_triangles(), f);
        EXPECT_EQ(m.n_nodes(), f / 2 + 2); // Euler: V - E + F = 2 with E = 3F/2
        EXPECT_EQ(build_hinges(m).size(), static_cast<std::size_t>(3 * f / 2));
    }
    const TriangleMesh paper = icosphere(4, 1.0);
    EXPECT_EQ(paper.n_triangles(), 5120);
    EXPECT_EQ(paper.n_nodes(), 2562);
}

TEST(Mesh, IcosphereVolumeAndAreaConvergeToTheSphere)
{
    // An inscribed polyhedron: volume and area below the sphere's by O(h^2), falling
    // 4x per level (measured ratios 3.9-4.0); at level 4 the volume is 0.3 % short.
    double previous = 1.0;
    for (int level = 2; level <= 5; ++level) {
        const TriangleMesh m = icosphere(level, 2.0);
        const double v = enclosed_volume(m.nodes, m) / (4.0 / 3.0 * std::numbers::pi * 8.0);
        const double a = surface_area(m.nodes, m) / (4.0 * std::numbers::pi * 4.0);
        EXPECT_LT(v, 1.0);
        EXPECT_LT(a, 1.0);
        if (level > 2) {
            EXPECT_NEAR((1.0 - previous) / (1.0 - v), 4.0, 0.3) << "level " << level;
        }
        previous = v;
        if (level == 4) {
            EXPECT_NEAR(v, 1.0, 4e-3);
        }
    }
}

TEST(Mesh, BiconcaveShapeHasTheEvansFungThickness)
{
    // Evans-Fung: largest thickness max of sqrt(1 - r^2)(c0 + c2 r^2 + c4 r^4) a =
    // 0.6562 a at r = 0.700; volume 2 pi a^3 int_0^1 r h(r) dr = 0.3758 (4/3 pi a^3),
    // both by quadrature of the formula (94 um^3 for a = 3.91 um: a red cell). The mesh
    // (level 5, nodes mapped from the sphere) resolves them to better than 1 %.
    const TriangleMesh m = biconcave(5, 1.0);
    double z_max = 0.0;
    for (const Vec3& v : m.nodes)
        z_max = std::max(z_max, v.z);
    EXPECT_NEAR(2.0 * z_max, 0.6562, 6e-3);
    const double reduced = enclosed_volume(m.nodes, m) / (4.0 / 3.0 * std::numbers::pi);
    EXPECT_NEAR(reduced, 0.3758, 3.8e-3);
    EXPECT_EQ(build_hinges(m).size(), static_cast<std::size_t>(3 * m.n_triangles() / 2));
}

} // namespace
} // namespace capflow::membrane

namespace capflow::membrane {
namespace {

TEST(MeshOrdering, ReorderingKeepsTheSurface)
{
    const TriangleMesh m = icosphere(3, 1.0);
    std::vector<int> reversed(m.nodes.size());
    for (std::size_t i = 0; i < reversed.size(); ++i)
        reversed[i] = static_cast<int>(reversed.size() - 1 - i);
    const TriangleMesh r = reorder_nodes(m, reversed);
    // Renumbering changes no geometry: volume and area to round-off, same hinges.
    EXPECT_NEAR(enclosed_volume(r.nodes, r), enclosed_volume(m.nodes, m), 1e-13);
    EXPECT_NEAR(surface_area(r.nodes, r), surface_area(m.nodes, m), 1e-13);
    EXPECT_EQ(build_hinges(r).size(), build_hinges(m).size());
    if (metis_available()) {
        const std::vector<int> order = metis_node_order(m);
        std::vector<int> sorted = order;
        std::sort(sorted.begin(), sorted.end());
        for (std::size_t i = 0; i < sorted.size(); ++i)
            ASSERT_EQ(sorted[i], static_cast<int>(i)) << "not a permutation";
        const TriangleMesh o = reorder_nodes(m, order);
        EXPECT_NEAR(enclosed_volume(o.nodes, o), enclosed_volume(m.nodes, m), 1e-13);
    }
}

} // namespace
} // namespace capflow::membrane
