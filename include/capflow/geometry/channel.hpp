#pragma once
/// Channel shapes, periodic along z, in lattice units.
///
/// Lattice nodes sit at cell centres: node (i, j) is at X = i + 1/2 - nx/2,
/// Y = j + 1/2 - ny/2 from the channel axis. The wall is the exact surface
/// (circle, planes), not the staircase of nodes: bounce-back puts it half-way
/// along each cut link, Bouzidi's rule at the exact intersection.

#include <array>
#include <string>

namespace capflow::geometry {

enum class Shape { tube, plates, duct };

Shape parse_shape(const std::string& name);
std::string to_string(Shape shape);

/// Cross-section of the channel and its box; the same for every z.
struct Channel {
    Shape shape = Shape::tube;
    double half_width = 8.0;   ///< R (tube), H (plates: gap/2; duct: half-width along y)
    double half_width_x = 8.0; ///< duct: half-width along x; unused for tube and plates
    int nx = 16, ny = 16, nz = 1;
    /// Wall velocity along z of the wall at Y = +H and at Y = -H (plates only).
    double upper_wall_velocity = 0.0;
    double lower_wall_velocity = 0.0;

    bool periodic_x() const { return shape == Shape::plates; }
    /// Position of node (i, j) relative to the axis.
    double node_x(int i) const { return i + 0.5 - 0.5 * nx; }
    double node_y(int j) const { return j + 0.5 - 0.5 * ny; }
    /// True where (X, Y) lies strictly inside the channel.
    bool is_inside(double x, double y) const;
    /// Fraction s in (0, 1] of the link from the fluid point (x, y) towards (x - ex, y - ey)
    /// at which the wall is crossed. Requires the far end to lie outside.
    double wall_fraction(double x, double y, int ex, int ey) const;
    /// Velocity (z component) of the wall met along a cut link with y-component ey.
    double wall_velocity(int ey) const;
    /// Cross-section area of the exact shape.
    double area() const;
};

/// Builds the box around the shape: half_width in cells, width_x (plates: periodic
/// extent; duct: full width along x), length nz in cells.
Channel make_channel(Shape shape, double half_width, double width_x, int nz);

/// u_max / (F H^2 / nu) of the steady flow driven by the force density F
/// (the inverse of the shape's Poiseuille number): 1/4 (tube), 1/2 (plates),
/// and the series value for the rectangular duct (0.2947 for a square).
double centre_velocity_coefficient(const Channel& channel);

} // namespace capflow::geometry
