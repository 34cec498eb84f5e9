#include "stream_collide_launch.hpp"

namespace capflow::lbm::detail {

template <class Real>
StreamCollideFn<Real> select_mrt(WallRuleKind wall, bool with_force_field)
{
    return select_for_collision<Real, MrtCollision>(wall, with_force_field);
}

template StreamCollideFn<float> select_mrt<float>(WallRuleKind, bool);
template StreamCollideFn<double> select_mrt<double>(WallRuleKind, bool);

} // namespace capflow::lbm::detail
