#include "capflow/io/snapshot.hpp"

#include "capflow/core/error.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <fstream>
#include <sstream>

namespace capflow::io {

namespace {

void write_dataset(hid_t file, const std::string& name, hid_t file_type, hid_t memory_type,
                   const std::vector<hsize_t>& dims, const void* data)
{
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    const hid_t set =
        H5Dcreate2(file, name.c_str(), file_type, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    const herr_t status =
        set < 0 ? -1 : H5Dwrite(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    if (set >= 0)
        H5Dclose(set);
    H5Pclose(lcpl);
    H5Sclose(space);
    if (status < 0)
        throw Error("HDF5: cannot write " + name);
}

std::string snapshot_name(long step)
{
    return fmt::format("snapshot_{:010d}.h5", step);
}

/// A structured grid of points (velocity, density) in HDF5 group `group` of every
/// snapshot, as one XDMF time series. Dimensions, origin and spacing in z, y, x order,
/// the order of 3DCoRectMesh.
struct GridSeries {
    std::string group;
    int dims[3];
    double origin[3];
    double spacing;
};

void write_grid_xdmf(const std::string& folder, const GridSeries& g, const std::vector<long>& steps,
                     const std::vector<double>& times)
{
    const int nz = g.dims[0], ny = g.dims[1], nx = g.dims[2];
    std::ostringstream x;
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      << fmt::format("<Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
                     g.group);
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const std::string file = snapshot_name(steps[i]);
        x << fmt::format("<Grid Name=\"step {}\" GridType=\"Uniform\">\n<Time Value=\"{:.9g}\"/>\n",
                         steps[i], times[i]);
        x << fmt::format("<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{} {} {}\"/>\n", nz,
                         ny, nx);
        x << "<Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
          << fmt::format("<DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">{} {} "
                         "{}</DataItem>\n",
                         g.origin[0], g.origin[1], g.origin[2])
          << fmt::format("<DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">{0} {0} "
                         "{0}</DataItem>\n</Geometry>\n",
                         g.spacing);
        x << fmt::format("<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
                         "<DataItem Dimensions=\"{} {} {} 3\" NumberType=\"Float\" Precision=\"4\" "
                         "Format=\"HDF\">{}:/{}/velocity</DataItem>\n</Attribute>\n",
                         nz, ny, nx, file, g.group);
        x << fmt::format("<Attribute Name=\"density\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                         "<DataItem Dimensions=\"{} {} {}\" NumberType=\"Float\" Precision=\"4\" "
                         "Format=\"HDF\">{}:/{}/density</DataItem>\n</Attribute>\n</Grid>\n",
                         nz, ny, nx, file, g.group);
    }
    x << "</Grid>\n</Domain>\n</Xdmf>\n";
    std::ofstream(folder + "/" + g.group + ".xdmf") << x.str();
}

/// The series of a mid-plane: one point thick along its normal.
GridSeries plane_series(const FluidPlane& p)
{
    const bool normal_x = p.normal == 'x';
    return {std::string("midplane_") + p.normal,
            {p.nz, normal_x ? p.n_across : 1, normal_x ? 1 : p.n_across},
            {0.0, normal_x ? 0.0 : p.position, normal_x ? p.position : 0.0},
            1.0};
}

void write_membrane_xdmf(const std::string& folder, const MembraneSnapshot& m,
                         const std::vector<long>& steps, const std::vector<double>& times)
{
    const std::size_t n = m.points.size() / 3, t = m.triangles.size() / 3;
    std::ostringstream x;
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      << "<Grid Name=\"membrane\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const std::string file = snapshot_name(steps[i]);
        x << fmt::format("<Grid Name=\"step {}\" GridType=\"Uniform\">\n<Time Value=\"{:.9g}\"/>\n",
                         steps[i], times[i]);
        x << fmt::format("<Topology TopologyType=\"Triangle\" NumberOfElements=\"{}\">\n"
                         "<DataItem Dimensions=\"{} 3\" NumberType=\"Int\" Format=\"HDF\">"
                         "{}:/membrane/triangles</DataItem>\n</Topology>\n",
                         t, t, file);
        x << fmt::format("<Geometry GeometryType=\"XYZ\">\n<DataItem Dimensions=\"{} 3\" "
                         "NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">"
                         "{}:/membrane/points</DataItem>\n</Geometry>\n",
                         n, file);
        for (const char* name : {"T1", "T2", "T_iso"})
            x << fmt::format("<Attribute Name=\"{0}\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
                             "<DataItem Dimensions=\"{1}\" NumberType=\"Float\" Precision=\"8\" "
                             "Format=\"HDF\">{2}:/membrane/{0}</DataItem>\n</Attribute>\n",
                             name, t, file);
        x << fmt::format("<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
                         "<DataItem Dimensions=\"{} 3\" NumberType=\"Float\" Precision=\"8\" "
                         "Format=\"HDF\">{}:/membrane/velocity</DataItem>\n</Attribute>\n</Grid>\n",
                         n, file);
    }
    x << "</Grid>\n</Domain>\n</Xdmf>\n";
    std::ofstream(folder + "/membrane.xdmf") << x.str();
}

} // namespace

void write_snapshot(const std::string& folder, long step, double t_star, const FluidSnapshot& fluid,
                    const MembraneSnapshot* membrane, const std::vector<long>& steps,
                    const std::vector<double>& times)
{
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const std::string path = folder + "/" + snapshot_name(step);
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0)
        throw Error("HDF5: cannot create " + path);
    try {
        const auto nz = static_cast<hsize_t>(fluid.nz), ny = static_cast<hsize_t>(fluid.ny),
                   nx = static_cast<hsize_t>(fluid.nx);
        write_dataset(file, "fluid/velocity", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {nz, ny, nx, 3},
                      fluid.velocity.data());
        write_dataset(file, "fluid/density", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {nz, ny, nx},
                      fluid.density.data());
        for (const FluidPlane& p : fluid.midplanes) {
            const GridSeries g = plane_series(p);
            const hsize_t pz = g.dims[0], py = g.dims[1], px = g.dims[2];
            write_dataset(file, g.group + "/velocity", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT,
                          {pz, py, px, 3}, p.velocity.data());
            write_dataset(file, g.group + "/density", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT,
                          {pz, py, px}, p.density.data());
        }
        if (membrane) {
            const hsize_t n = membrane->points.size() / 3, t = membrane->triangles.size() / 3;
            write_dataset(file, "membrane/points", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 3},
                          membrane->points.data());
            write_dataset(file, "membrane/triangles", H5T_STD_I32LE, H5T_NATIVE_INT, {t, 3},
                          membrane->triangles.data());
            write_dataset(file, "membrane/T1", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {t},
                          membrane->t1.data());
            write_dataset(file, "membrane/T2", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {t},
                          membrane->t2.data());
            write_dataset(file, "membrane/T_iso", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {t},
                          membrane->t_iso.data());
            write_dataset(file, "membrane/velocity", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 3},
                          membrane->node_velocity.data());
        }
        const double time = t_star;
        const hid_t space = H5Screate(H5S_SCALAR);
        const hid_t attribute =
            H5Acreate2(file, "t_star", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(attribute, H5T_NATIVE_DOUBLE, &time);
        H5Aclose(attribute);
        H5Sclose(space);
    } catch (...) {
        H5Fclose(file);
        throw;
    }
    H5Fclose(file);
    write_grid_xdmf(folder,
                    {"fluid",
                     {fluid.nz, fluid.ny, fluid.nx},
                     {0.0, 0.0, 0.0},
                     static_cast<double>(fluid.stride)},
                    steps, times);
    for (const FluidPlane& p : fluid.midplanes)
        write_grid_xdmf(folder, plane_series(p), steps, times);
    if (membrane)
        write_membrane_xdmf(folder, *membrane, steps, times);
}

void write_timeseries_h5(const std::string& csv_path, const std::string& h5_path)
{
    std::ifstream in(csv_path);
    std::string line;
    if (!std::getline(in, line))
        return;
    std::vector<std::string> names;
    std::stringstream header(line);
    for (std::string name; std::getline(header, name, ',');)
        names.push_back(name);
    std::vector<std::vector<double>> columns(names.size());
    while (std::getline(in, line)) {
        std::stringstream fields(line);
        std::string field;
        for (std::size_t i = 0; i < names.size() && std::getline(fields, field, ','); ++i)
            columns[i].push_back(field == "nan" ? std::nan("") : std::stod(field));
    }
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t file = H5Fcreate(h5_path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0)
        throw Error("HDF5: cannot create " + h5_path);
    for (std::size_t i = 0; i < names.size(); ++i)
        write_dataset(file, names[i], H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
                      {static_cast<hsize_t>(columns[i].size())}, columns[i].data());
    H5Fclose(file);
}

} // namespace capflow::io
