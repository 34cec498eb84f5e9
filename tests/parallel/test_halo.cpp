// The halo exchange: every population that crosses a z-face arrives in the right
// ghost cell of the right neighbour, through the periodic ends too; the slab split is
// balanced and refuses more ranks than slices.
#include "capflow/core/device_buffer.hpp"
#include "capflow/core/error.hpp"
#include "capflow/lbm/d3q19.hpp"
#include "capflow/parallel/halo_exchange.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

namespace capflow::parallel {
namespace {

TEST(Slabs, BalancedAndContiguous)
{
    const SlabDecomposition d = SlabDecomposition::make(10, 3, 0);
    EXPECT_EQ(d.count(0), 4);
    EXPECT_EQ(d.count(1), 3);
    EXPECT_EQ(d.count(2), 3);
    EXPECT_EQ(d.begin(1), 4);
    EXPECT_EQ(d.begin(2), 7);
    for (int z = -10; z < 20; ++z) {
        const int k = ((z % 10) + 10) % 10;
        const int r = d.owner_of(z);
        EXPECT_TRUE(k >= d.begin(r) && k < d.begin(r) + d.count(r)) << "z = " << z;
    }
    EXPECT_THROW(SlabDecomposition::make(2, 3, 0), Error);
}

/// The value a population of global slice z carries in this test.
double tag(int q, int global_z, Index node)
{
    return 1000.0 * q + 10.0 * global_z + node * 1e-3;
}

TEST(Halo, FacePopulationsArriveInTheNeighboursGhosts)
{
    Communicator comm = Communicator::world();
    const int nz = 7; // uneven over 2 and 3 ranks
    const SlabDecomposition d = SlabDecomposition::make(nz, comm.size(), comm.rank());
    const Index n_slice = 6, nl = d.local_count(), n = n_slice * (nl + 2);
    std::vector<double> f(lbm::n_velocities * n, -1.0);
    for (int q = 0; q < lbm::n_velocities; ++q)
        for (Index k = 1; k <= nl; ++k)
            for (Index s = 0; s < n_slice; ++s)
                f[q * n + k * n_slice + s] = tag(q, d.local_begin() + static_cast<int>(k) - 1, s);
    DeviceBuffer<double> device(f);
    HaloExchange<double> halo(comm, d, n_slice);
    halo.start(device.data());
    halo.finish(device.data());
    const std::vector<double> out = device.to_host();
    const int below = (d.local_begin() + nz - 1) % nz; // global slice under the slab
    const int above = (d.local_begin() + nl) % nz;     // and over it
    for (int q = 0; q < lbm::n_velocities; ++q)
        for (Index s = 0; s < n_slice; ++s) {
            const double ghost_low = out[q * n + s];
            const double ghost_high = out[q * n + (nl + 1) * n_slice + s];
            // Up-going populations come from the slice below, down-going from above;
            // the other fourteen are not sent (the pull never reads them in a ghost).
            // One rank sends nothing: its pull wraps at the slab's ends instead.
            const bool sent_up = lbm::cz(q) == 1 && comm.size() > 1;
            const bool sent_down = lbm::cz(q) == -1 && comm.size() > 1;
            EXPECT_EQ(ghost_low, sent_up ? tag(q, below, s) : -1.0) << "q " << q;
            EXPECT_EQ(ghost_high, sent_down ? tag(q, above, s) : -1.0) << "q " << q;
        }
    // The slab itself is untouched.
    for (int q = 0; q < lbm::n_velocities; ++q)
        for (Index k = 1; k <= nl; ++k)
            EXPECT_EQ(out[q * n + k * n_slice], f[q * n + k * n_slice]);
}

TEST(Halo, TransportFollowsTheMpiAndTheEnvironment)
{
    // ctest runs this binary with the default (on the CPU backend MPI takes the buffers
    // themselves) and once with CAPFLOW_HALO_TRANSPORT=staged: the staged run must really
    // stage, or the host-copy path would go untested.
    Communicator comm = Communicator::world();
    if (comm.size() == 1)
        GTEST_SKIP() << "one rank exchanges no messages";
    const SlabDecomposition slabs = SlabDecomposition::make(8, comm.size(), comm.rank());
    const HaloExchange<double> halo(comm, slabs, 6);
    const char* forced = std::getenv("CAPFLOW_HALO_TRANSPORT");
    const std::string choice = forced ? forced : "";
    if (choice == "staged")
        EXPECT_TRUE(halo.host_staged());
    else
        EXPECT_EQ(halo.host_staged(), !Communicator::accepts_backend_memory());
}

} // namespace
} // namespace capflow::parallel
