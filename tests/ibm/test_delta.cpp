// The delta kernels: partition of unity, zero first moment, support, and Peskin's
// sum-of-squares property, for shifts across a cell.
#include "capflow/ibm/delta.hpp"

#include <gtest/gtest.h>

namespace capflow::ibm {
namespace {

struct Sums {
    double zeroth = 0, first = 0, squares = 0;
    int support = 0;
};

Sums sums(DeltaKind kind, double x)
{
    Sums s;
    const DeltaStencil st = delta_stencil(kind, x);
    for (int i = st.first - 2; i < st.first + st.count + 2; ++i) {
        const double w = delta_weight(kind, i - x);
        const bool inside = i >= st.first && i < st.first + st.count;
        if (!inside) {
            EXPECT_EQ(w, 0.0) << "weight outside the stencil at shift " << x;
        }
        s.zeroth += w;
        s.first += (i - x) * w;
        s.squares += w * w;
        s.support += w > 0.0;
    }
    return s;
}

TEST(Delta, MomentsAndSupport)
{
    // Exact properties of the kernels (round-off bound 1e-14) for 41 shifts in a cell.
    for (int k = 0; k <= 40; ++k) {
        const double x = 3.0 + k / 40.0;
        const Sums p = sums(DeltaKind::peskin4, x);
        EXPECT_NEAR(p.zeroth, 1.0, 1e-14);
        EXPECT_NEAR(p.first, 0.0, 1e-14);
        EXPECT_NEAR(p.squares, 3.0 / 8.0, 1e-14);
        EXPECT_LE(p.support, 4);
        const Sums r = sums(DeltaKind::roma3, x);
        EXPECT_NEAR(r.zeroth, 1.0, 1e-14);
        EXPECT_NEAR(r.first, 0.0, 1e-14);
        EXPECT_NEAR(r.squares, 0.5, 1e-14);
        EXPECT_LE(r.support, 3);
        const Sums l = sums(DeltaKind::linear2, x);
        EXPECT_NEAR(l.zeroth, 1.0, 1e-14);
        EXPECT_NEAR(l.first, 0.0, 1e-14);
        EXPECT_LE(l.support, 2);
    }
    EXPECT_EQ(delta_weight(DeltaKind::peskin4, 2.0), 0.0);
    EXPECT_NEAR(delta_weight(DeltaKind::peskin4, 0.0), 0.5, 1e-15);
    EXPECT_NEAR(delta_weight(DeltaKind::roma3, 0.0), 2.0 / 3.0, 1e-15);
}

} // namespace
} // namespace capflow::ibm
