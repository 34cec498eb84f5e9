#include "stream_collide_launch.hpp"

namespace capflow::lbm::detail {

template <class Real>
StreamCollideFn<Real> select_bgk(WallRuleKind wall, bool with_force_field, CacheHint hint)
{
    return select_for_collision<Real, BgkCollision>(wall, with_force_field, hint);
}

template StreamCollideFn<float> select_bgk<float>(WallRuleKind, bool, CacheHint);
template StreamCollideFn<double> select_bgk<double>(WallRuleKind, bool, CacheHint);

} // namespace capflow::lbm::detail
