#include "capflow/io/checkpoint.hpp"

#include "capflow/core/error.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <regex>
#include <type_traits>

#if defined(CAPFLOW_USE_MPI)
#include <mpi.h>
#endif
#if defined(CAPFLOW_USE_MPI) && defined(H5_HAVE_PARALLEL)
#define CAPFLOW_PARALLEL_HDF5 1
#endif

namespace capflow::io {

namespace {

constexpr int tag_slab = 31;
constexpr hsize_t n_q = 19;

/// An HDF5 handle closed by its matching function.
class Handle {
public:
    Handle(hid_t id, herr_t (*close)(hid_t), const std::string& what) : m_id(id), m_close(close)
    {
        if (id < 0)
            throw Error("HDF5: cannot " + what);
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle()
    {
        if (m_id >= 0)
            m_close(m_id);
    }
    operator hid_t() const { return m_id; }

private:
    hid_t m_id;
    herr_t (*m_close)(hid_t);
};

void check(herr_t status, const std::string& what)
{
    if (status < 0)
        throw Error("HDF5: cannot " + what);
}

template <class Real>
hid_t file_type()
{
    return std::is_same_v<Real, float> ? H5T_IEEE_F32LE : H5T_IEEE_F64LE;
}

template <class Real>
hid_t memory_type()
{
    return std::is_same_v<Real, float> ? H5T_NATIVE_FLOAT : H5T_NATIVE_DOUBLE;
}

template <class Real>
std::uint64_t word_of(Real value)
{
    if constexpr (std::is_same_v<Real, float>) {
        std::uint32_t w;
        std::memcpy(&w, &value, sizeof(w));
        return w;
    } else {
        std::uint64_t w;
        std::memcpy(&w, &value, sizeof(w));
        return w;
    }
}

/// Partial checksum of a slab of [19][nz][n_slice] at global slice z_begin.
template <class Real>
std::uint64_t slab_checksum(const std::vector<Real>& data, int z_begin, int nz_local, int nz,
                            std::uint64_t n_slice)
{
    std::uint64_t sum = 0;
    const std::uint64_t block = static_cast<std::uint64_t>(nz_local) * n_slice;
    for (std::uint64_t q = 0; q < n_q; ++q)
        for (std::uint64_t c = 0; c < block; ++c) {
            const std::uint64_t global =
                (q * static_cast<std::uint64_t>(nz) + static_cast<std::uint64_t>(z_begin)) *
                    n_slice +
                c;
            sum += word_of(data[q * block + c]) * (2 * global + 1);
        }
    return sum;
}

std::uint64_t vector_checksum(const std::vector<double>& data)
{
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < data.size(); ++i)
        sum += word_of(data[i]) * (2 * static_cast<std::uint64_t>(i) + 1);
    return sum;
}

void write_attribute(hid_t object, const char* name, hid_t type, const void* value)
{
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar space");
    Handle attribute(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                     std::string("create attribute ") + name);
    check(H5Awrite(attribute, type, value), std::string("write attribute ") + name);
}

void write_string(hid_t object, const char* name, const std::string& text)
{
    Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "copy a string type");
    check(H5Tset_size(type, std::max<std::size_t>(1, text.size())), "size a string type");
    Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create a scalar space");
    Handle attribute(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                     std::string("create attribute ") + name);
    const std::string padded = text.empty() ? std::string(1, '\0') : text;
    check(H5Awrite(attribute, type, padded.data()), std::string("write attribute ") + name);
}

template <class T>
T read_scalar(hid_t object, const char* name, hid_t type)
{
    Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose,
                     std::string("open attribute ") + name);
    T value{};
    check(H5Aread(attribute, type, &value), std::string("read attribute ") + name);
    return value;
}

std::string read_string(hid_t object, const char* name)
{
    Handle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose,
                     std::string("open attribute ") + name);
    Handle type(H5Aget_type(attribute), H5Tclose, "get a string type");
    const std::size_t size = H5Tget_size(type);
    std::string text(size, '\0');
    check(H5Aread(attribute, type, text.data()), std::string("read attribute ") + name);
    const auto end = text.find('\0');
    return end == std::string::npos ? text : text.substr(0, end);
}

void write_header(hid_t file, const CheckpointHeader& h)
{
    const std::int64_t step = h.step;
    write_attribute(file, "step", H5T_NATIVE_INT64, &step);
    write_attribute(file, "t_star", H5T_NATIVE_DOUBLE, &h.t_star);
    write_attribute(file, "target_mass", H5T_NATIVE_DOUBLE, &h.target_mass);
    const std::int32_t lattice[3] = {h.nx, h.ny, h.nz};
    write_attribute(file, "nx", H5T_NATIVE_INT32, &lattice[0]);
    write_attribute(file, "ny", H5T_NATIVE_INT32, &lattice[1]);
    write_attribute(file, "nz", H5T_NATIVE_INT32, &lattice[2]);
    const std::int32_t restartable = h.restartable ? 1 : 0;
    write_attribute(file, "restartable", H5T_NATIVE_INT32, &restartable);
    write_string(file, "precision", h.precision);
    write_string(file, "scene", h.scene_text);
    write_string(file, "fingerprint", h.fingerprint);
    write_string(file, "version", h.version);
}

CheckpointHeader read_header(hid_t file)
{
    CheckpointHeader h;
    h.step = read_scalar<std::int64_t>(file, "step", H5T_NATIVE_INT64);
    h.t_star = read_scalar<double>(file, "t_star", H5T_NATIVE_DOUBLE);
    h.target_mass = read_scalar<double>(file, "target_mass", H5T_NATIVE_DOUBLE);
    h.nx = read_scalar<std::int32_t>(file, "nx", H5T_NATIVE_INT32);
    h.ny = read_scalar<std::int32_t>(file, "ny", H5T_NATIVE_INT32);
    h.nz = read_scalar<std::int32_t>(file, "nz", H5T_NATIVE_INT32);
    h.restartable = read_scalar<std::int32_t>(file, "restartable", H5T_NATIVE_INT32) != 0;
    h.precision = read_string(file, "precision");
    h.scene_text = read_string(file, "scene");
    h.fingerprint = read_string(file, "fingerprint");
    h.version = read_string(file, "version");
    return h;
}

/// Selects the slab [z_begin, z_begin + nz_local) of [19][nz][ny][nx] in `space`.
void select_slab(hid_t space, int z_begin, int nz_local, int ny, int nx)
{
    const hsize_t start[4] = {0, static_cast<hsize_t>(z_begin), 0, 0};
    const hsize_t count[4] = {n_q, static_cast<hsize_t>(nz_local), static_cast<hsize_t>(ny),
                              static_cast<hsize_t>(nx)};
    check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr),
          "select a slab");
}

template <class Real>
void write_slab(hid_t dataset, hid_t transfer, const std::vector<Real>& data, int z_begin,
                int nz_local, int ny, int nx)
{
    Handle file_space(H5Dget_space(dataset), H5Sclose, "get the populations' space");
    const hsize_t count[4] = {n_q, static_cast<hsize_t>(nz_local), static_cast<hsize_t>(ny),
                              static_cast<hsize_t>(nx)};
    Handle memory_space(H5Screate_simple(4, count, nullptr), H5Sclose, "create a slab space");
    select_slab(file_space, z_begin, nz_local, ny, nx);
    check(H5Dwrite(dataset, memory_type<Real>(), memory_space, file_space, transfer, data.data()),
          "write the populations");
}

template <class Real>
std::vector<Real> read_slab(hid_t dataset, int z_begin, int nz_local, int ny, int nx)
{
    Handle file_space(H5Dget_space(dataset), H5Sclose, "get the populations' space");
    const hsize_t count[4] = {n_q, static_cast<hsize_t>(nz_local), static_cast<hsize_t>(ny),
                              static_cast<hsize_t>(nx)};
    Handle memory_space(H5Screate_simple(4, count, nullptr), H5Sclose, "create a slab space");
    select_slab(file_space, z_begin, nz_local, ny, nx);
    std::vector<Real> data(n_q * static_cast<std::size_t>(nz_local) * ny * nx);
    check(H5Dread(dataset, memory_type<Real>(), memory_space, file_space, H5P_DEFAULT, data.data()),
          "read the populations (truncated file?)");
    return data;
}

void write_matrix(hid_t group, const char* name, const std::vector<double>& data, bool writer,
                  hid_t transfer)
{
    const hsize_t dims[2] = {data.size() / 3, 3};
    Handle space(H5Screate_simple(2, dims, nullptr), H5Sclose, "create a membrane space");
    Handle dataset(
        H5Dcreate2(group, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose, std::string("create ") + name);
    const std::uint64_t checksum = vector_checksum(data);
    write_attribute(dataset, "checksum", H5T_NATIVE_UINT64, &checksum);
    Handle memory(H5Screate_simple(2, dims, nullptr), H5Sclose, "create a membrane space");
    if (!writer) {
        check(H5Sselect_none(memory), "select nothing");
        check(H5Sselect_none(space), "select nothing");
    }
    check(H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory, space, transfer, data.data()),
          std::string("write ") + name);
}

std::vector<double> read_matrix(hid_t group, const char* name)
{
    Handle dataset(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose, std::string("open ") + name);
    Handle space(H5Dget_space(dataset), H5Sclose, "get a membrane space");
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(space, dims, nullptr);
    std::vector<double> data(dims[0] * dims[1]);
    check(H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()),
          std::string("read ") + name + " (truncated file?)");
    if (vector_checksum(data) != read_scalar<std::uint64_t>(dataset, "checksum", H5T_NATIVE_UINT64))
        throw Error(std::string("checksum of /membrane/") + name + " does not match: corrupted");
    return data;
}

/// The header, /fluid and the (empty) /fluid/populations with its checksum; returns the
/// dataset, to be closed by the caller.
template <class Real>
hid_t create_checkpoint_layout(hid_t file, const CheckpointHeader& header, std::uint64_t checksum)
{
    write_header(file, header);
    Handle fluid(H5Gcreate2(file, "fluid", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                 "create /fluid");
    const hsize_t dims[4] = {n_q, static_cast<hsize_t>(header.nz), static_cast<hsize_t>(header.ny),
                             static_cast<hsize_t>(header.nx)};
    Handle space(H5Screate_simple(4, dims, nullptr), H5Sclose, "create a space");
    const hid_t dataset = H5Dcreate2(fluid, "populations", file_type<Real>(), space, H5P_DEFAULT,
                                     H5P_DEFAULT, H5P_DEFAULT);
    if (dataset >= 0)
        write_attribute(dataset, "checksum", H5T_NATIVE_UINT64, &checksum);
    return dataset;
}

/// /membrane/positions and /membrane/forces (nothing without a capsule); `writer` is the
/// rank whose data lands (the others take part in the collective calls with no data).
void write_membrane(hid_t file, const MembraneState& membrane, bool writer, hid_t transfer)
{
    if (membrane.positions.empty())
        return;
    Handle group(H5Gcreate2(file, "membrane", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                 "create /membrane");
    write_matrix(group, "positions", membrane.positions, writer, transfer);
    write_matrix(group, "forces", membrane.forces, writer, transfer);
}

/// Reads back this rank's slab (and the membrane on rank 0) and compares the checksums.
template <class Real>
void verify(const std::string& path, int z_begin, int nz_local, const parallel::Communicator& comm)
{
    FluidSlab<Real> slab;
    slab.z_begin = z_begin;
    slab.nz_local = nz_local;
    MembraneState membrane;
    read_checkpoint(path, slab, membrane, comm);
}

} // namespace

CheckpointIo default_checkpoint_io()
{
#if defined(CAPFLOW_PARALLEL_HDF5)
    return CheckpointIo::collective;
#else
    return CheckpointIo::through_root;
#endif
}

template <class Real>
void write_checkpoint(const std::string& path, const CheckpointHeader& header,
                      const FluidSlab<Real>& slab, const MembraneState& membrane,
                      const parallel::Communicator& comm, CheckpointIo mode)
{
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors become exceptions, not prints
    const std::string tmp = path + ".tmp";
    const int ny = header.ny, nx = header.nx;
    const std::uint64_t n_slice = static_cast<std::uint64_t>(nx) * ny;
    const std::uint64_t checksum = comm.sum_wrapping(
        slab_checksum(slab.populations, slab.z_begin, slab.nz_local, header.nz, n_slice));
    bool collective = mode == CheckpointIo::collective && comm.size() > 1;
#if !defined(CAPFLOW_PARALLEL_HDF5)
    collective = false;
#endif
    double failed = 0.0;
    std::string message;
    try {
        if (collective) {
#if defined(CAPFLOW_PARALLEL_HDF5)
            Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "create a file access list");
            check(H5Pset_fapl_mpio(access, MPI_COMM_WORLD, MPI_INFO_NULL), "set MPI-IO");
            Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access), H5Fclose,
                        "create " + tmp);
            Handle transfer(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "create a transfer list");
            check(H5Pset_dxpl_mpio(transfer, H5FD_MPIO_COLLECTIVE), "set collective transfer");
            Handle dataset(create_checkpoint_layout<Real>(file, header, checksum), H5Dclose,
                           "create /fluid/populations");
            write_slab(dataset, transfer, slab.populations, slab.z_begin, slab.nz_local, ny, nx);
            write_membrane(file, membrane, comm.is_root(), transfer);
#endif
        } else if (comm.is_root()) {
            // Through rank 0: its own slab, then every other rank's in turn.
            Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose,
                        "create " + tmp);
            Handle dataset(create_checkpoint_layout<Real>(file, header, checksum), H5Dclose,
                           "create /fluid/populations");
            write_slab(dataset, H5P_DEFAULT, slab.populations, slab.z_begin, slab.nz_local, ny, nx);
            for (int r = 1; r < comm.size(); ++r) {
                int extent[2];
                comm.receive(extent, sizeof(extent), r, tag_slab);
                std::vector<Real> other(n_q * static_cast<std::size_t>(extent[1]) * n_slice);
                comm.receive(other.data(), other.size() * sizeof(Real), r, tag_slab);
                write_slab(dataset, H5P_DEFAULT, other, extent[0], extent[1], ny, nx);
            }
            write_membrane(file, membrane, true, H5P_DEFAULT);
        } else {
            const int extent[2] = {slab.z_begin, slab.nz_local};
            comm.send(extent, sizeof(extent), 0, tag_slab);
            comm.send(slab.populations.data(), slab.populations.size() * sizeof(Real), 0, tag_slab);
        }
    } catch (const Error& e) {
        failed = 1.0;
        message = e.what();
    }
    if (comm.max(failed) > 0.0)
        throw Error("checkpoint " + path +
                    " not written: " + (message.empty() ? "another rank failed" : message));
    // Reopen and verify before the rename: the previous checkpoint stays until then.
    try {
        verify<Real>(tmp, slab.z_begin, slab.nz_local, comm);
    } catch (const Error& e) {
        throw Error("checkpoint " + tmp + " failed its verification: " + e.what());
    }
    if (comm.is_root())
        std::filesystem::rename(tmp, path);
    comm.barrier();
}

CheckpointHeader read_checkpoint_header(const std::string& path, const parallel::Communicator& comm)
{
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    double failed = 0.0;
    CheckpointHeader h;
    std::string message;
    try {
        if (!std::filesystem::exists(path))
            throw Error("no such file");
        Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                    "open it as HDF5 (truncated or not a checkpoint?)");
        h = read_header(file);
    } catch (const Error& e) {
        failed = 1.0;
        message = e.what();
    }
    if (comm.max(failed) > 0.0)
        throw Error("checkpoint " + path + ": " + message);
    return h;
}

template <class Real>
void read_checkpoint(const std::string& path, FluidSlab<Real>& slab, MembraneState& membrane,
                     const parallel::Communicator& comm)
{
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    double failed = 0.0;
    std::string message;
    std::uint64_t partial = 0, stored = 0;
    CheckpointHeader h;
    try {
        Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
                    "open " + path + " (truncated or not a checkpoint?)");
        h = read_header(file);
        Handle dataset(H5Dopen2(file, "fluid/populations", H5P_DEFAULT), H5Dclose,
                       "open /fluid/populations");
        Handle type(H5Dget_type(dataset), H5Tclose, "get the population type");
        if (H5Tget_size(type) != sizeof(Real))
            throw Error("the populations are stored in " + h.precision +
                        ", not in the precision asked for");
        slab.populations = read_slab<Real>(dataset, slab.z_begin, slab.nz_local, h.ny, h.nx);
        partial = slab_checksum(slab.populations, slab.z_begin, slab.nz_local, h.nz,
                                static_cast<std::uint64_t>(h.nx) * h.ny);
        stored = read_scalar<std::uint64_t>(dataset, "checksum", H5T_NATIVE_UINT64);
        if (H5Lexists(file, "membrane", H5P_DEFAULT) > 0) {
            Handle group(H5Gopen2(file, "membrane", H5P_DEFAULT), H5Gclose, "open /membrane");
            membrane.positions = read_matrix(group, "positions");
            membrane.forces = read_matrix(group, "forces");
        }
    } catch (const Error& e) {
        failed = 1.0;
        message = e.what();
    }
    if (comm.max(failed) > 0.0)
        throw Error("checkpoint " + path + ": " + (message.empty() ? "unreadable" : message));
    // The slabs of all ranks cover the lattice once: their partial sums add up to the
    // checksum of the whole dataset.
    if (comm.sum_wrapping(partial) != stored)
        throw Error("checkpoint " + path +
                    ": the checksum of /fluid/populations does not match (corrupted file)");
}

std::string latest_checkpoint(const std::string& folder)
{
    const std::regex name(R"(checkpoint_(\d+)\.h5)");
    std::string best;
    long best_step = -1;
    std::error_code ignored;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ignored)) {
        std::smatch m;
        const std::string file = entry.path().filename().string();
        if (std::regex_match(file, m, name) && std::stol(m[1]) > best_step) {
            best_step = std::stol(m[1]);
            best = entry.path().string();
        }
    }
    return best;
}

void prune_checkpoints(const std::string& folder, int keep)
{
    const std::regex name(R"(checkpoint_(\d+)\.h5)");
    std::vector<std::pair<long, std::filesystem::path>> found;
    std::error_code ignored;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ignored)) {
        std::smatch m;
        const std::string file = entry.path().filename().string();
        if (std::regex_match(file, m, name))
            found.emplace_back(std::stol(m[1]), entry.path());
    }
    std::sort(found.begin(), found.end());
    for (std::size_t i = 0; i + static_cast<std::size_t>(keep) < found.size(); ++i)
        std::filesystem::remove(found[i].second, ignored);
}

#define CAPFLOW_INSTANTIATE(Real)                                                                  \
    template void write_checkpoint<Real>(const std::string&, const CheckpointHeader&,              \
                                         const FluidSlab<Real>&, const MembraneState&,             \
                                         const parallel::Communicator&, CheckpointIo);             \
    template void read_checkpoint<Real>(const std::string&, FluidSlab<Real>&, MembraneState&,      \
                                        const parallel::Communicator&);
CAPFLOW_INSTANTIATE(float)
CAPFLOW_INSTANTIATE(double)
#undef CAPFLOW_INSTANTIATE

} // namespace capflow::io
