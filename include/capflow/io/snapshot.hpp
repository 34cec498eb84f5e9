#pragma once
/// Snapshots for viewing (ParaView): the fluid's velocity and density on a (possibly
/// decimated) grid and the membrane mesh with its tensions and node velocities, one
/// HDF5 file per snapshot, and an XDMF file per series (fluid.xdmf, membrane.xdmf)
/// that lists every snapshot as a time step. Written by rank 0.

#include <string>
#include <vector>

namespace capflow::io {

/// A full-resolution plane through the channel axis, along z: the y-z plane (normal x)
/// or the x-z plane (normal y). Where the axis lies between two cell planes (an even
/// number of cells across) the values are the mean of the two: the plane at the axis.
struct FluidPlane {
    char normal = 'x';           ///< 'x': points (y, z); 'y': points (x, z)
    double position = 0.0;       ///< the plane's coordinate along its normal (lattice)
    int n_across = 0, nz = 0;    ///< points across (ny or nx) and along z
    std::vector<float> velocity; ///< [nz][n_across][3]
    std::vector<float> density;  ///< [nz][n_across]
};

struct FluidSnapshot {
    int nx = 0, ny = 0, nz = 0;        ///< points (after decimation)
    int stride = 1;                    ///< lattice cells between points
    std::vector<float> velocity;       ///< [nz][ny][nx][3], lattice units
    std::vector<float> density;        ///< [nz][ny][nx], rho
    std::vector<FluidPlane> midplanes; ///< none, or the planes of normal x and y
};

struct MembraneSnapshot {
    std::vector<double> points;        ///< [n][3] lattice coordinates (z unwrapped)
    std::vector<int> triangles;        ///< [m][3]
    std::vector<double> t1, t2, t_iso; ///< per triangle, over Gs
    std::vector<double> node_velocity; ///< [n][3]
};

/// Writes DIR/snapshot_NNNNNNNNNN.h5 and rewrites DIR/fluid.xdmf, DIR/membrane.xdmf and
/// (with mid-planes) DIR/midplane_x.xdmf and DIR/midplane_y.xdmf with every snapshot
/// listed so far (`times` and `steps`, this one included).
void write_snapshot(const std::string& folder, long step, double t_star, const FluidSnapshot& fluid,
                    const MembraneSnapshot* membrane, const std::vector<long>& steps,
                    const std::vector<double>& times);

/// timeseries.h5 beside timeseries.csv: one dataset per CSV column.
void write_timeseries_h5(const std::string& csv_path, const std::string& h5_path);

} // namespace capflow::io
