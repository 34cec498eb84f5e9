#include "stream_collide_launch.hpp"

namespace capflow::lbm::detail {

template <class Real>
StreamCollideFn<Real> select_bgk(WallRuleKind wall, bool with_force_field)
{
    return select_for_collision<Real, BgkCollision>(wall, with_force_field);
}

template StreamCollideFn<float> select_bgk<float>(WallRuleKind, bool);
template StreamCollideFn<double> select_bgk<double>(WallRuleKind, bool);

} // namespace capflow::lbm::detail
