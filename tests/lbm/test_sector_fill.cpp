// The fused step writes whole 32-byte sectors: every sector of the output that holds a
// fluid cell is written in full (its solid cells take the rest state), and no sector of
// solid cells alone is touched. A partial sector costs the GPU a read of it from memory
// before the write (kernels/stream.hpp, sector_populations).
#include "capflow/lbm/fluid_kernels.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace capflow::lbm {
namespace {

// A disk of fluid in a 13 x 11 cross-section, 5 slices: n_slice = 143 and n_cells = 715
// are odd, so a slice's first cell sits at a different place in its sector for every
// population and every slice, and the fill of one phase is not the fill of another.
constexpr Index nx = 13, ny = 11, nz = 5;

SliceBoundary disk()
{
    SliceBoundary b;
    b.kind.assign(static_cast<std::size_t>(nx * ny), 0);
    b.link_mask.assign(b.kind.size(), 0);
    b.link_offset.assign(b.kind.size(), 0);
    for (Index y = 0; y < ny; ++y)
        for (Index x = 0; x < nx; ++x) {
            const double dx = static_cast<double>(x) - 6.0, dy = static_cast<double>(y) - 5.0;
            if (dx * dx + dy * dy < 4.5 * 4.5)
                b.kind[static_cast<std::size_t>(x + nx * y)] = 1;
        }
    return b;
}

/// Steps the disk once with every box launch and checks each sector of the output, the
/// populations stored as `format` (per_sector of them a sector); `marker` (exact in the
/// format) fills the output first, a value no step writes.
template <class Real>
void expect_whole_sectors(PopulationFormat format, std::size_t per_sector, Real marker)
{
    const SliceBoundary boundary = disk();
    for (const CellLaunch launch : {CellLaunch::box, CellLaunch::tiles_16x2, CellLaunch::tiles_8x4,
                                    CellLaunch::fluid_cells}) {
        SCOPED_TRACE("launch " + std::to_string(static_cast<int>(launch)));
        Lattice<Real> lattice(LatticeShape{nx, ny, nz, false}, boundary, false,
                              PopulationStorage::box, format);
        lattice.set_cell_launch(launch);
        const auto n = static_cast<std::size_t>(lattice.n_cells());
        // The output buffer holds the marker; the input a small uniform state.
        lattice.load_populations(std::vector<Real>(n_velocities * n, marker));
        lattice.swap();
        lattice.load_populations(std::vector<Real>(n_velocities * n, Real(0.01)));
        StepInputs<Real> inputs;
        select_stream_collide<Real>(CollisionKind::bgk, WallRuleKind::bounce_back,
                                    false)(lattice, inputs, 0, nz);
        lattice.swap();
        const std::vector<Real> f = lattice.populations_to_host();

        // The arrays start on a sector (cudaMalloc: 256 bytes, the host allocator: 64), so
        // the sector of entry e is e / per_sector.
        const auto fluid = [&](std::size_t e) {
            return boundary.kind[(e % n) % static_cast<std::size_t>(nx * ny)] != 0;
        };
        std::size_t shared = 0, solid_only = 0;
        for (std::size_t first = 0; first < f.size(); first += per_sector) {
            const std::size_t end = std::min(first + per_sector, f.size());
            bool has_fluid = false, has_solid = false;
            for (std::size_t e = first; e < end; ++e)
                (fluid(e) ? has_fluid : has_solid) = true;
            for (std::size_t e = first; e < end; ++e) {
                if (fluid(e))
                    EXPECT_NE(f[e], marker) << "fluid entry " << e << " not written";
                else if (has_fluid)
                    EXPECT_EQ(f[e], Real(0)) << "solid entry " << e << " of a shared sector";
                else
                    EXPECT_EQ(f[e], marker) << "solid entry " << e << " of a solid sector";
            }
            shared += has_fluid && has_solid;
            solid_only += !has_fluid;
        }
        // Both kinds of sector occur, so both checks above ran.
        EXPECT_GT(shared, 0u);
        EXPECT_GT(solid_only, 0u);
    }
}

template <class Real>
class SectorFill : public ::testing::Test {
};
using Precisions = ::testing::Types<float, double>;
TYPED_TEST_SUITE(SectorFill, Precisions);

TYPED_TEST(SectorFill, TheStepWritesWholeSectorsWhereFluidIsAndNothingElse)
{
    using Real = TypeParam;
    expect_whole_sectors<Real>(PopulationFormat::full, sector_populations<Real>, Real(1234.5));
}

TEST(SectorFillFp16s, TheStepWritesWholeSectorsOfSixteenPopulations)
{
    // 2-byte populations: 16 a sector, so 16 phases of a slice's start (LatticeView::
    // sector_fill). The marker 1.5 is stored exactly (1.5 x 2^15 = 49152 in binary16).
    expect_whole_sectors<float>(PopulationFormat::fp16s, sector_populations<Fp16s>, 1.5f);
}

} // namespace
} // namespace capflow::lbm
