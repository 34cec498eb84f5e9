#include "capflow/geometry/channel.hpp"

#include "capflow/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace capflow::geometry {

Shape parse_shape(const std::string& name)
{
    if (name == "tube")
        return Shape::tube;
    if (name == "plates")
        return Shape::plates;
    if (name == "duct")
        return Shape::duct;
    throw InputError("channel.shape", "'" + name + "' is not one of tube | plates | duct");
}

std::string to_string(Shape shape)
{
    switch (shape) {
    case Shape::tube:
        return "tube";
    case Shape::plates:
        return "plates";
    default:
        return "duct";
    }
}

bool Channel::is_inside(double x, double y) const
{
    switch (shape) {
    case Shape::tube:
        return x * x + y * y < half_width * half_width;
    case Shape::plates:
        return std::abs(y) < half_width;
    default:
        return std::abs(x) < half_width_x && std::abs(y) < half_width;
    }
}

namespace {

/// Parameter s in (0, 1] where x - s e crosses the plane coordinate = wall.
double plane_crossing(double coordinate, int e, double wall)
{
    if (e == 0)
        return std::numeric_limits<double>::infinity();
    const double s = (coordinate - wall) / e;
    return (s > 0.0 && s <= 1.0) ? s : std::numeric_limits<double>::infinity();
}

} // namespace

double Channel::wall_fraction(double x, double y, int ex, int ey) const
{
    double s = std::numeric_limits<double>::infinity();
    switch (shape) {
    case Shape::tube: {
        // |p - s e|^2 = R^2 with |p| < R: the positive root of a s^2 + b s + c = 0.
        const double a = ex * ex + ey * ey;
        const double b = -2.0 * (x * ex + y * ey);
        const double c = x * x + y * y - half_width * half_width;
        s = (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
        break;
    }
    case Shape::plates:
        s = std::min(plane_crossing(y, ey, half_width), plane_crossing(y, ey, -half_width));
        break;
    case Shape::duct:
        s = std::min({plane_crossing(y, ey, half_width), plane_crossing(y, ey, -half_width),
                      plane_crossing(x, ex, half_width_x), plane_crossing(x, ex, -half_width_x)});
        break;
    }
    if (!(s > 0.0 && s <= 1.0 + 1e-12))
        throw Error("wall_fraction: link does not cross the wall (internal error)");
    return std::min(s, 1.0);
}

double Channel::wall_velocity(int ey) const
{
    if (shape != Shape::plates)
        return 0.0;
    // The link goes from y towards y - ey: it meets the upper wall when ey < 0.
    return ey < 0 ? upper_wall_velocity : lower_wall_velocity;
}

double Channel::area() const
{
    switch (shape) {
    case Shape::tube:
        return std::numbers::pi * half_width * half_width;
    case Shape::plates:
        return 2.0 * half_width * nx;
    default:
        return 4.0 * half_width * half_width_x;
    }
}

Channel make_channel(Shape shape, double half_width, double width_x, int nz)
{
    Channel channel;
    channel.shape = shape;
    channel.half_width = half_width;
    channel.nz = nz;
    // The box spans the shape; nodes beyond it in a non-periodic direction are solid.
    channel.ny = static_cast<int>(std::ceil(2.0 * half_width - 1e-9));
    switch (shape) {
    case Shape::tube:
        channel.nx = channel.ny;
        channel.half_width_x = half_width;
        break;
    case Shape::plates:
        channel.nx = std::max(1, static_cast<int>(std::lround(width_x)));
        channel.half_width_x = 0.5 * channel.nx;
        break;
    case Shape::duct:
        channel.half_width_x = 0.5 * width_x;
        channel.nx = static_cast<int>(std::ceil(width_x - 1e-9));
        break;
    }
    return channel;
}

double centre_velocity_coefficient(const Channel& channel)
{
    switch (channel.shape) {
    case Shape::tube:
        return 0.25;
    case Shape::plates:
        return 0.5;
    default: {
        // Rectangular duct |x| < b, |y| < a (a = half_width): u(0,0) F^-1 nu a^-2 =
        // 1/2 - (16/pi^3) sum_n (-1)^n / ((2n+1)^3 cosh((2n+1) pi b / (2a)))
        // (White, Viscous Fluid Flow, eq. 3-48, with the series at the centre).
        const double a = channel.half_width, b = channel.half_width_x;
        double sum = 0.0;
        for (int n = 0; n < 200; ++n) {
            const double k = 2.0 * n + 1.0;
            const double term = (n % 2 == 0 ? 1.0 : -1.0) /
                                (k * k * k * std::cosh(k * std::numbers::pi * b / (2.0 * a)));
            sum += term;
            if (std::abs(term) < 1e-18)
                break;
        }
        return 0.5 - 16.0 / (std::numbers::pi * std::numbers::pi * std::numbers::pi) * sum;
    }
    }
}

} // namespace capflow::geometry
