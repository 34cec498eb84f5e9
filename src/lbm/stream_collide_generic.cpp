#include "stream_collide_launch.hpp"

namespace capflow::lbm::detail {

template <class Real>
StreamCollideFn<Real> select_generic()
{
    return &launch_stream_collide<Real, RuntimeCollision, RuntimeWallRule, ForceField::per_cell>;
}

template StreamCollideFn<float> select_generic<float>();
template StreamCollideFn<double> select_generic<double>();

} // namespace capflow::lbm::detail
