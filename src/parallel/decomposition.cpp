#include "capflow/parallel/decomposition.hpp"

#include "capflow/core/error.hpp"

namespace capflow::parallel {

SlabDecomposition SlabDecomposition::make(int nz, int n_ranks, int rank)
{
    if (n_ranks < 1 || rank < 0 || rank >= n_ranks)
        throw Error("SlabDecomposition: rank " + std::to_string(rank) + " of " +
                    std::to_string(n_ranks));
    // Every slab needs at least one slice, the width of the D3Q19 halo.
    if (n_ranks > nz)
        throw Error("the channel has " + std::to_string(nz) + " slices along z, fewer than the " +
                    std::to_string(n_ranks) + " ranks: run on at most " + std::to_string(nz) +
                    " ranks (each needs a slab at least one slice thick) or lengthen the channel "
                    "(channel.length_over_a0)");
    return {nz, n_ranks, rank};
}

int SlabDecomposition::owner_of(long z) const
{
    long k = z % nz;
    if (k < 0)
        k += nz;
    int r = static_cast<int>(k * n_ranks / nz);
    while (r > 0 && begin(r) > k)
        --r;
    while (r + 1 < n_ranks && begin(r + 1) <= k)
        ++r;
    return r;
}

} // namespace capflow::parallel
