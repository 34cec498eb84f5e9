#pragma once
/// Snapshots for viewing (ParaView): the fluid's velocity and density on a (possibly
/// decimated) grid and the membrane mesh with its tensions and node velocities, one
/// HDF5 file per snapshot, and an XDMF file per series (fluid.xdmf, membrane.xdmf)
/// that lists every snapshot as a time step. Written by rank 0.

#include <string>
#include <vector>

namespace capflow::io {

struct FluidSnapshot {
    int nx = 0, ny = 0, nz = 0;  ///< points (after decimation)
    int stride = 1;              ///< lattice cells between points
    std::vector<float> velocity; ///< [nz][ny][nx][3], lattice units
    std::vector<float> density;  ///< [nz][ny][nx], rho
};

struct MembraneSnapshot {
    std::vector<double> points;        ///< [n][3] lattice coordinates (z unwrapped)
    std::vector<int> triangles;        ///< [m][3]
    std::vector<double> t1, t2, t_iso; ///< per triangle, over Gs
    std::vector<double> node_velocity; ///< [n][3]
};

/// Writes DIR/snapshot_NNNNNNNNNN.h5 and rewrites DIR/fluid.xdmf and DIR/membrane.xdmf
/// with every snapshot listed so far (`times` and `steps`, this one included).
void write_snapshot(const std::string& folder, long step, double t_star, const FluidSnapshot& fluid,
                    const MembraneSnapshot* membrane, const std::vector<long>& steps,
                    const std::vector<double>& times);

/// timeseries.h5 beside timeseries.csv: one dataset per CSV column.
void write_timeseries_h5(const std::string& csv_path, const std::string& h5_path);

} // namespace capflow::io
