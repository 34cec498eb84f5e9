#include "stream_collide_launch.hpp"

namespace capflow::lbm::detail {

template <class Real>
StreamCollideFn<Real> select_trt(WallRuleKind wall, bool with_force_field, CacheHint hint)
{
    return select_for_collision<Real, TrtCollision>(wall, with_force_field, hint);
}

template StreamCollideFn<float> select_trt<float>(WallRuleKind, bool, CacheHint);
template StreamCollideFn<double> select_trt<double>(WallRuleKind, bool, CacheHint);

} // namespace capflow::lbm::detail
