#include "capflow/geometry/wall_links.hpp"

#include "capflow/lbm/d3q19.hpp"

namespace capflow::geometry {

WallLinks build_wall_links(const Channel& channel)
{
    const int nx = channel.nx, ny = channel.ny;
    const auto n_slice = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    WallLinks links;
    links.kind.assign(n_slice, static_cast<std::uint8_t>(NodeKind::solid));
    links.link_mask.assign(n_slice, 0u);
    links.link_offset.assign(n_slice, 0);

    const auto fluid_at = [&](int i, int j) {
        if (channel.periodic_x())
            i = (i % nx + nx) % nx;
        if (i < 0 || i >= nx || j < 0 || j >= ny)
            return false;
        return channel.is_inside(channel.node_x(i), channel.node_y(j));
    };

    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const std::size_t s = static_cast<std::size_t>(j) * nx + i;
            if (!fluid_at(i, j))
                continue;
            ++links.n_fluid;
            std::uint32_t mask = 0;
            const auto first = static_cast<std::int32_t>(links.fraction.size());
            for (int q = 1; q < lbm::n_velocities; ++q) {
                const int ex = lbm::cx(q), ey = lbm::cy(q);
                if (fluid_at(i - ex, j - ey))
                    continue;
                mask |= 1u << q;
                const double x = channel.node_x(i), y = channel.node_y(j);
                links.fraction.push_back(channel.wall_fraction(x, y, ex, ey));
                links.wall_velocity_z.push_back(channel.wall_velocity(ey));
            }
            links.link_mask[s] = mask;
            links.link_offset[s] = first;
            links.kind[s] = static_cast<std::uint8_t>(mask ? NodeKind::boundary : NodeKind::bulk);
            if (mask)
                ++links.n_boundary;
        }
    links.n_links = static_cast<long>(links.fraction.size());
    return links;
}

} // namespace capflow::geometry
