#pragma once
/// Room on every multiprocessor for a second stream's kernels beside a long kernel that
/// would otherwise fill them: while a ResidencyCap is alive, the kernels for_each
/// launches ask for enough dynamic shared memory (they use none of it) that at most
/// `blocks` of their blocks reside on a multiprocessor at once. The fused fluid kernel
/// in fp32 holds all 65,536 registers of a multiprocessor with its 4 blocks of 256
/// threads, so a block of the capsule's chain beside it must wait for a fluid block to
/// end; with 3 resident the chain's blocks find registers free at once. On the CPU
/// backend this does nothing.

#include <cstddef>

namespace capflow {

class ResidencyCap {
public:
    /// blocks <= 0: no cap (the scope does nothing).
    explicit ResidencyCap(int blocks);
    ~ResidencyCap();
    ResidencyCap(const ResidencyCap&) = delete;
    ResidencyCap& operator=(const ResidencyCap&) = delete;

private:
    std::size_t m_previous = 0;
};

namespace detail {

/// The dynamic shared memory [bytes] per block that for_each's launches ask for now
/// (0 outside a ResidencyCap).
std::size_t residency_cap_bytes();

/// The dynamic shared memory per block that leaves at most `blocks` blocks on one
/// multiprocessor of `shared_per_multiprocessor` bytes, `reserved_per_block` of which
/// each block takes for the system, with `kept_free` bytes left over for other kernels'
/// blocks where that leaves no room for one block more (0 where no cap is asked for or
/// none fits).
std::size_t residency_cap_bytes_for(int blocks, std::size_t shared_per_multiprocessor,
                                    std::size_t reserved_per_block, std::size_t kept_free);

} // namespace detail

} // namespace capflow
