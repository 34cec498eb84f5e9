#pragma once
/// The periodic channel cut into contiguous z-slabs, one per rank: slab r holds the
/// global slices [begin(r), begin(r) + count(r)); counts differ by at most one, the
/// larger first. Each rank's lattice adds one ghost slice below and above its slab.

#include <string>

namespace capflow::parallel {

struct SlabDecomposition {
    int nz = 1; ///< global slices
    int n_ranks = 1;
    int rank = 0;

    /// Throws an Error naming the rank count when some slab would be empty.
    static SlabDecomposition make(int nz, int n_ranks, int rank);

    int count(int r) const { return nz / n_ranks + (r < nz % n_ranks ? 1 : 0); }
    int begin(int r) const { return r * (nz / n_ranks) + (r < nz % n_ranks ? r : nz % n_ranks); }
    int local_count() const { return count(rank); }
    int local_begin() const { return begin(rank); }
    /// Rank holding global slice z (taken modulo nz).
    int owner_of(long z) const;
    int lower() const { return (rank + n_ranks - 1) % n_ranks; }
    int upper() const { return (rank + 1) % n_ranks; }
};

} // namespace capflow::parallel
