#pragma once
/// Checkpoints: one HDF5 file holding everything a run needs to continue exactly.
///
///   /fluid/populations   [19][nz][ny][nx] in the storage precision (global indexing;
///                        each rank writes its z-hyperslab)
///   /membrane/positions  [n][3] fp64, unwrapped lattice coordinates   (with a capsule)
///   /membrane/forces     [n][3] fp64, the forces spread in the last step
///   attributes           step, t_star, target_mass, precision, lattice, the scene
///                        text, the physics fingerprint, the code version, and a
///                        checksum per dataset
///
/// Written collectively with parallel HDF5 where the library has it, or through rank 0
/// (the same file) where it has not; written to NAME.tmp, closed, reopened and its
/// checksums verified, then renamed: a crash at any point leaves the previous
/// checkpoint intact. The checksum of a dataset is sum_i w_i (2 i + 1) mod 2^64 over its
/// words w_i at global index i: position-sensitive, and summable across ranks.

#include "capflow/parallel/communicator.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace capflow::io {

struct CheckpointHeader {
    long step = 0;
    double t_star = 0.0;
    double target_mass = 0.0;
    std::string precision; ///< fp32 | fp64
    int nx = 0, ny = 0, nz = 0;
    std::string scene_text;
    std::string fingerprint; ///< physics keys that a restart must match, one per line
    std::string version;
    bool restartable = true; ///< false for a blow-up diagnostic dump
};

/// This rank's part of the fluid: global slices z_begin .. z_begin + nz_local - 1,
/// populations q-major ([19][nz_local][ny][nx]).
template <class Real>
struct FluidSlab {
    int z_begin = 0, nz_local = 0;
    std::vector<Real> populations;
};

struct MembraneState {
    std::vector<double> positions, forces; ///< 3 n each; empty without a capsule
};

/// How the file is written: collectively (parallel HDF5) or through rank 0.
enum class CheckpointIo { collective, through_root };
/// The configure-time choice: collective when HDF5 is parallel and MPI is on.
CheckpointIo default_checkpoint_io();

template <class Real>
void write_checkpoint(const std::string& path, const CheckpointHeader& header,
                      const FluidSlab<Real>& slab, const MembraneState& membrane,
                      const parallel::Communicator& comm,
                      CheckpointIo mode = default_checkpoint_io());

/// Reads the header (every rank) and checks the checksums; throws an Error naming the
/// file and what is wrong (missing, truncated, corrupted).
CheckpointHeader read_checkpoint_header(const std::string& path,
                                        const parallel::Communicator& comm);

/// Reads this rank's slab (slab.z_begin, slab.nz_local set by the caller: any
/// decomposition) and the membrane state; every rank reads its own part (serial HDF5
/// readers may share a file), and the checksums are verified across the ranks.
template <class Real>
void read_checkpoint(const std::string& path, FluidSlab<Real>& slab, MembraneState& membrane,
                     const parallel::Communicator& comm);

/// The newest checkpoint (highest step) in a folder; empty if none.
std::string latest_checkpoint(const std::string& folder);

/// Keeps the `keep` newest checkpoints of a folder, removes the older ones.
void prune_checkpoints(const std::string& folder, int keep);

} // namespace capflow::io
