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

void write_fluid_xdmf(const std::string& folder, const FluidSnapshot& f,
                      const std::vector<long>& steps, const std::vector<double>& times)
{
    std::ostringstream x;
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      << "<Grid Name=\"fluid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const std::string file = snapshot_name(steps[i]);
        x << fmt::format("<Grid Name=\"step {}\" GridType=\"Uniform\">\n<Time Value=\"{:.9g}\"/>\n",
                         steps[i], times[i]);
        x << fmt::format("<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{} {} {}\"/>\n",
                         f.nz, f.ny, f.nx);
        x << "<Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
          << "<DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">0 0 0</DataItem>\n"
          << fmt::format("<DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">{0} {0} "
                         "{0}</DataItem>\n</Geometry>\n",
                         f.stride);
        x << fmt::format("<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
                         "<DataItem Dimensions=\"{} {} {} 3\" NumberType=\"Float\" Precision=\"4\" "
                         "Format=\"HDF\">{}:/fluid/velocity</DataItem>\n</Attribute>\n",
                         f.nz, f.ny, f.nx, file);
        x << fmt::format("<Attribute Name=\"density\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                         "<DataItem Dimensions=\"{} {} {}\" NumberType=\"Float\" Precision=\"4\" "
                         "Format=\"HDF\">{}:/fluid/density</DataItem>\n</Attribute>\n</Grid>\n",
                         f.nz, f.ny, f.nx, file);
    }
    x << "</Grid>\n</Domain>\n</Xdmf>\n";
    std::ofstream(folder + "/fluid.xdmf") << x.str();
}

/// One XDMF series for a mid-plane: a 3DCoRectMesh one point thick along its normal
/// (dimensions and origin in z, y, x order).
void write_plane_xdmf(const std::string& folder, const FluidPlane& p,
                      const std::vector<long>& steps, const std::vector<double>& times)
{
    const std::string name = std::string("midplane_") + p.normal;
    const int ny = p.normal == 'x' ? p.n_across : 1, nx = p.normal == 'x' ? 1 : p.n_across;
    const double ox = p.normal == 'x' ? p.position : 0.0, oy = p.normal == 'x' ? 0.0 : p.position;
    std::ostringstream x;
    x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
      << fmt::format("<Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
                     name);
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const std::string file = snapshot_name(steps[i]);
        x << fmt::format("<Grid Name=\"step {}\" GridType=\"Uniform\">\n<Time Value=\"{:.9g}\"/>\n",
                         steps[i], times[i]);
        x << fmt::format("<Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{} {} {}\"/>\n",
                         p.nz, ny, nx);
        x << "<Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
          << fmt::format("<DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">0 {} "
                         "{}</DataItem>\n",
                         oy, ox)
          << "<DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">1 1 1</DataItem>\n"
          << "</Geometry>\n";
        x << fmt::format("<Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">\n"
                         "<DataItem Dimensions=\"{} {} {} 3\" NumberType=\"Float\" Precision=\"4\" "
                         "Format=\"HDF\">{}:/{}/velocity</DataItem>\n</Attribute>\n",
                         p.nz, ny, nx, file, name);
        x << fmt::format("<Attribute Name=\"density\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                         "<DataItem Dimensions=\"{} {} {}\" NumberType=\"Float\" Precision=\"4\" "
                         "Format=\"HDF\">{}:/{}/density</DataItem>\n</Attribute>\n</Grid>\n",
                         p.nz, ny, nx, file, name);
    }
    x << "</Grid>\n</Domain>\n</Xdmf>\n";
    std::ofstream(folder + "/" + name + ".xdmf") << x.str();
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
            const std::string name = std::string("midplane_") + p.normal;
            const auto pz = static_cast<hsize_t>(p.nz), pn = static_cast<hsize_t>(p.n_across);
            const hsize_t py = p.normal == 'x' ? pn : 1, px = p.normal == 'x' ? 1 : pn;
            write_dataset(file, name + "/velocity", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT,
                          {pz, py, px, 3}, p.velocity.data());
            write_dataset(file, name + "/density", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT, {pz, py, px},
                          p.density.data());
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
    write_fluid_xdmf(folder, fluid, steps, times);
    for (const FluidPlane& p : fluid.midplanes)
        write_plane_xdmf(folder, p, steps, times);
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
