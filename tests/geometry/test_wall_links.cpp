// Channel geometry: exact wall fractions and the cut links of a cross-section.
#include "capflow/geometry/channel.hpp"
#include "capflow/geometry/wall_links.hpp"
#include "capflow/lbm/d3q19.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace capflow::geometry {
namespace {

TEST(Channel, TubeWallFractionLiesOnTheCircle)
{
    const Channel tube = make_channel(Shape::tube, 10.3, 0.0, 4);
    const WallLinks links = build_wall_links(tube);
    long link = 0;
    for (int j = 0; j < tube.ny; ++j)
        for (int i = 0; i < tube.nx; ++i) {
            const std::size_t s = static_cast<std::size_t>(j) * tube.nx + i;
            for (int q = 1; q < lbm::n_velocities; ++q)
                if ((links.link_mask[s] >> q) & 1u) {
                    const double f = links.fraction[static_cast<std::size_t>(link++)];
                    const double x = tube.node_x(i) - f * lbm::cx(q);
                    const double y = tube.node_y(j) - f * lbm::cy(q);
                    // The crossing is on the circle to round-off (a quadratic root).
                    EXPECT_NEAR(std::hypot(x, y), 10.3, 1e-12);
                    EXPECT_GT(f, 0.0);
                    EXPECT_LE(f, 1.0);
                }
        }
    EXPECT_EQ(link, links.n_links);
    // Nodes inside the circle: the area pi R^2 within the perimeter's O(R) lattice error.
    EXPECT_NEAR(static_cast<double>(links.n_fluid), std::numbers::pi * 10.3 * 10.3,
                2.0 * std::numbers::pi * 10.3 * 0.5);
}

TEST(Channel, PlatesAtIntegerHalfWidthCutLinksHalfWay)
{
    // Nodes at cell centres and walls at y = +-H with integer 2H: bounce-back's wall.
    const Channel plates = make_channel(Shape::plates, 6.0, 5.0, 3);
    const WallLinks links = build_wall_links(plates);
    EXPECT_EQ(links.n_fluid, 5 * 12);
    for (const double f : links.fraction)
        EXPECT_DOUBLE_EQ(f, 0.5);
    // Periodic in x: only links with a y component are cut, 5 per node on each wall row.
    EXPECT_EQ(links.n_links, 2 * 5 * 5);
}

TEST(Channel, DuctCornerNodesSeeBothWalls)
{
    const Channel duct = make_channel(Shape::duct, 4.0, 8.0, 1);
    const WallLinks links = build_wall_links(duct);
    EXPECT_EQ(links.n_fluid, 64);
    const std::uint32_t corner = links.link_mask[0];
    // Node (0, 0) pulls from x-1 and y-1: the directions with cx = +1 or cy = +1 are cut.
    for (int q = 1; q < lbm::n_velocities; ++q)
        EXPECT_EQ(((corner >> q) & 1u) != 0, lbm::cx(q) == 1 || lbm::cy(q) == 1) << q;
}

TEST(Channel, CentreVelocityCoefficients)
{
    EXPECT_DOUBLE_EQ(centre_velocity_coefficient(make_channel(Shape::tube, 8, 0, 1)), 0.25);
    EXPECT_DOUBLE_EQ(centre_velocity_coefficient(make_channel(Shape::plates, 8, 4, 1)), 0.5);
    // Square duct: u_max = 0.2947 F a^2 / nu (White, Viscous Fluid Flow, table 3-2:
    // 4 u_max/(... ) gives 0.29468); five digits of the published value.
    EXPECT_NEAR(centre_velocity_coefficient(make_channel(Shape::duct, 8, 16, 1)), 0.29468, 2e-5);
}

} // namespace
} // namespace capflow::geometry
