#include "capflow/app/checkpointing.hpp"

#include "capflow/analysis/capsule_shape.hpp"
#include "capflow/core/error.hpp"
#include "capflow/io/checkpoint.hpp"
#include "capflow/io/snapshot.hpp"

#include <fmt/format.h>

#include <sstream>

namespace capflow::app {

std::string physics_fingerprint(const io::Scene& scene, const io::LatticeUnits& u,
                                const geometry::Channel& channel)
{
    std::string f;
    f += fmt::format("lattice = {} x {} x {}\n", channel.nx, channel.ny, channel.nz);
    f += fmt::format("precision = {}\n", io::to_string(scene.numerics.precision));
    // Named only where it is not the default, so that older checkpoints keep their print.
    if (scene.numerics.population_format != lbm::PopulationFormat::full)
        f += fmt::format("population_format = {}\n",
                         io::to_string(scene.numerics.population_format));
    f += fmt::format("shape = {}\n", geometry::to_string(channel.shape));
    f += fmt::format("collision = {}\n", io::to_string(scene.numerics.collision));
    f += fmt::format("trt_magic = {:.17g}\n", scene.numerics.trt_magic);
    f += fmt::format("wall = {}\n", io::to_string(scene.channel.wall));
    f += fmt::format("tau = {:.17g}\n", u.tau);
    f += fmt::format("body_force0 = {:.17g}\n", u.body_force0);
    f += fmt::format("pulsation_amplitude = {:.17g}\n", u.amplitude);
    f += fmt::format("omega = {:.17g}\n", u.omega);
    f += fmt::format("wall_velocity = {:.17g}\n", channel.upper_wall_velocity);
    if (scene.capsule) {
        const io::CapsuleScene& c = *scene.capsule;
        f += fmt::format("capsule.shape = {}\n", io::to_string(c.shape));
        f += fmt::format("capsule.law = {}\n", io::to_string(c.law));
        f += fmt::format("capsule.Gs = {:.17g}\n", u.shear_modulus);
        f += fmt::format("capsule.skalak_C = {:.17g}\n", c.skalak_c);
        f += fmt::format("capsule.k_b = {:.17g}\n", u.bending_modulus);
        f += fmt::format("capsule.k_v = {:.17g}\n", u.volume_stiffness);
        f += fmt::format("capsule.volume_projection = {}\n", c.volume_projection);
        f += fmt::format("capsule.mesh_level = {}\n", c.mesh_level);
        f += fmt::format("numerics.delta = {}\n", io::to_string(scene.numerics.delta));
        f += fmt::format("numerics.membrane_integrator = {}\n",
                         io::to_string(scene.numerics.membrane_integrator));
    } else {
        f += "capsule = none\n";
    }
    return f;
}

template <class Real>
void save_checkpoint(Simulation<Real>& sim, const io::Scene& scene, const std::string& path,
                     bool restartable)
{
    FluidSimulation<Real>& fluid = sim.fluid();
    io::CheckpointHeader h;
    h.step = fluid.step();
    h.t_star = fluid.t_star();
    h.target_mass = fluid.target_mass();
    h.precision = io::to_string(scene.numerics.precision);
    h.nx = fluid.channel().nx;
    h.ny = fluid.channel().ny;
    h.nz = fluid.channel().nz;
    h.scene_text = scene.text;
    h.fingerprint = physics_fingerprint(scene, fluid.units(), fluid.channel());
    h.version = std::string(CAPFLOW_VERSION) + " (" + CAPFLOW_GIT_COMMIT + ")";
    h.restartable = restartable;
    io::FluidSlab<Real> slab;
    slab.z_begin = fluid.slabs().local_begin();
    slab.nz_local = fluid.slabs().local_count();
    slab.populations = fluid.slab_populations();
    io::MembraneState membrane;
    if (const CapsuleStage<Real>* capsule = sim.capsule()) {
        for (const Vec3& v : capsule->positions())
            membrane.positions.insert(membrane.positions.end(), {v.x, v.y, v.z});
        for (const Vec3& v : capsule->forces())
            membrane.forces.insert(membrane.forces.end(), {v.x, v.y, v.z});
    }
    io::write_checkpoint(path, h, slab, membrane, fluid.communicator());
}

namespace {

std::vector<std::string> lines_of(const std::string& text)
{
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    return lines;
}

} // namespace

template <class Real>
void restore_checkpoint(Simulation<Real>& sim, const io::Scene& scene, const std::string& path)
{
    FluidSimulation<Real>& fluid = sim.fluid();
    const io::CheckpointHeader h = io::read_checkpoint_header(path, fluid.communicator());
    if (!h.restartable)
        throw InputError("--restart", path + " is a blow-up diagnostic dump, not a checkpoint");
    const std::string mine = physics_fingerprint(scene, fluid.units(), fluid.channel());
    if (mine != h.fingerprint) {
        const std::vector<std::string> a = lines_of(h.fingerprint), b = lines_of(mine);
        std::string differences;
        for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
            const std::string x = i < a.size() ? a[i] : "(none)",
                              y = i < b.size() ? b[i] : "(none)";
            if (x != y)
                differences += "\n  checkpoint: " + x + "\n  scene:      " + y;
        }
        throw InputError("--restart", path + " does not match the scene:" + differences);
    }
    io::FluidSlab<Real> slab;
    slab.z_begin = fluid.slabs().local_begin();
    slab.nz_local = fluid.slabs().local_count();
    io::MembraneState membrane;
    io::read_checkpoint(path, slab, membrane, fluid.communicator());
    fluid.restore(slab.populations, h.step, h.target_mass);
    if (CapsuleStage<Real>* capsule = sim.capsule()) {
        std::vector<Vec3> x, f;
        for (std::size_t i = 0; i + 2 < membrane.positions.size(); i += 3) {
            x.push_back(
                {membrane.positions[i], membrane.positions[i + 1], membrane.positions[i + 2]});
            f.push_back({membrane.forces[i], membrane.forces[i + 1], membrane.forces[i + 2]});
        }
        capsule->restore(x, f, fluid);
    }
}

namespace {

/// Rank 0 receives every rank's `local` (n_units units of unit_size floats each), in rank
/// order: the slabs in z order. Returns the concatenation on rank 0, nothing elsewhere.
std::vector<float> gather_slabs(parallel::Communicator& comm, const std::vector<float>& local,
                                int n_units, std::size_t unit_size, int tag)
{
    if (!comm.is_root()) {
        comm.send(&n_units, sizeof(int), 0, tag);
        comm.send(local.data(), local.size() * sizeof(float), 0, tag);
        return {};
    }
    std::vector<float> all = local;
    for (int r = 1; r < comm.size(); ++r) {
        int units = 0;
        comm.receive(&units, sizeof(int), r, tag);
        std::vector<float> part(static_cast<std::size_t>(units) * unit_size);
        comm.receive(part.data(), part.size() * sizeof(float), r, tag);
        all.insert(all.end(), part.begin(), part.end());
    }
    return all;
}

/// Splits points of (rho, ux, uy, uz) into the density and velocity arrays.
void split_points(const std::vector<float>& points, std::vector<float>& density,
                  std::vector<float>& velocity)
{
    for (std::size_t p = 0; p + 3 < points.size(); p += 4) {
        density.push_back(points[p]);
        velocity.insert(velocity.end(), {points[p + 1], points[p + 2], points[p + 3]});
    }
}

} // namespace

template <class Real>
void save_snapshot(Simulation<Real>& sim, const io::Scene& scene, const std::string& folder,
                   std::vector<long>& steps, std::vector<double>& times)
{
    FluidSimulation<Real>& fluid = sim.fluid();
    parallel::Communicator& comm = fluid.communicator();
    const int stride = scene.run.snapshot_stride;
    const int nx = fluid.channel().nx, ny = fluid.channel().ny, nz = fluid.channel().nz;
    const int px = (nx + stride - 1) / stride, py = (ny + stride - 1) / stride;
    std::vector<Real> rho, u;
    fluid.moments_to_host(rho, u);
    const std::size_t n = rho.size();
    // This rank's points: the global slices that are multiples of the stride.
    std::vector<float> local; // per point: rho, ux, uy, uz
    int local_slices = 0;
    const int begin = fluid.slabs().local_begin(), nl = fluid.slabs().local_count();
    for (int k = 1; k <= nl; ++k) {
        if ((begin + k - 1) % stride != 0)
            continue;
        ++local_slices;
        for (int j = 0; j < ny; j += stride)
            for (int i = 0; i < nx; i += stride) {
                const std::size_t c = (static_cast<std::size_t>(k) * ny + j) * nx + i;
                local.insert(local.end(),
                             {static_cast<float>(1.0 + rho[c]), static_cast<float>(u[c]),
                              static_cast<float>(u[n + c]), static_cast<float>(u[2 * n + c])});
            }
    }
    // The planes through the axis at full resolution: the mean of the two cell planes
    // around it where it lies between them (an even number of cells across).
    std::vector<float> plane_x, plane_y; // per slice: ny (resp. nx) points of rho, u
    if (scene.run.snapshot_midplanes)
        for (int k = 1; k <= nl; ++k) {
            const auto point = [&](std::vector<float>& out, int i0, int j0, int i1, int j1) {
                const std::size_t a = (static_cast<std::size_t>(k) * ny + j0) * nx + i0;
                const std::size_t b = (static_cast<std::size_t>(k) * ny + j1) * nx + i1;
                out.insert(out.end(), {static_cast<float>(1.0 + 0.5 * (rho[a] + rho[b])),
                                       static_cast<float>(0.5 * (u[a] + u[b])),
                                       static_cast<float>(0.5 * (u[n + a] + u[n + b])),
                                       static_cast<float>(0.5 * (u[2 * n + a] + u[2 * n + b]))});
            };
            for (int j = 0; j < ny; ++j)
                point(plane_x, (nx - 1) / 2, j, nx / 2, j);
            for (int i = 0; i < nx; ++i)
                point(plane_y, i, (ny - 1) / 2, i, ny / 2);
        }
    steps.push_back(fluid.step());
    times.push_back(fluid.t_star());
    // Rank 0 collects the slabs in z order and writes.
    const std::vector<float> all =
        gather_slabs(comm, local, local_slices, static_cast<std::size_t>(px) * py * 4, 41);
    std::vector<float> all_x, all_y;
    if (scene.run.snapshot_midplanes) {
        all_x = gather_slabs(comm, plane_x, nl, static_cast<std::size_t>(ny) * 4, 42);
        all_y = gather_slabs(comm, plane_y, nl, static_cast<std::size_t>(nx) * 4, 43);
    }
    if (!comm.is_root())
        return;
    io::FluidSnapshot f;
    f.nx = px;
    f.ny = py;
    f.nz = (nz + stride - 1) / stride;
    f.stride = stride;
    split_points(all, f.density, f.velocity);
    if (scene.run.snapshot_midplanes) {
        io::FluidPlane x_plane{'x', 0.5 * (nx - 1), ny, nz, {}, {}};
        io::FluidPlane y_plane{'y', 0.5 * (ny - 1), nx, nz, {}, {}};
        split_points(all_x, x_plane.density, x_plane.velocity);
        split_points(all_y, y_plane.density, y_plane.velocity);
        f.midplanes = {x_plane, y_plane};
    }
    io::MembraneSnapshot m;
    const CapsuleStage<Real>* capsule = sim.capsule();
    if (capsule) {
        const std::vector<Vec3> x = capsule->positions();
        for (const Vec3& v : x)
            m.points.insert(m.points.end(), {v.x, v.y, v.z});
        for (const auto& t : capsule->membrane().mesh().triangles)
            m.triangles.insert(m.triangles.end(), t.begin(), t.end());
        analysis::membrane_tensions(x, capsule->membrane().mesh(),
                                    capsule->membrane().reference_elements(),
                                    capsule->membrane().parameters().law, &m.t1, &m.t2);
        const double gs = capsule->membrane().parameters().law.shear_modulus;
        for (std::size_t e = 0; e < m.t1.size(); ++e) {
            m.t1[e] /= gs;
            m.t2[e] /= gs;
            m.t_iso.push_back(0.5 * (m.t1[e] + m.t2[e]));
        }
        for (const Vec3& v : capsule->node_velocities())
            m.node_velocity.insert(m.node_velocity.end(), {v.x, v.y, v.z});
    }
    io::write_snapshot(folder, fluid.step(), fluid.t_star(), f, capsule ? &m : nullptr, steps,
                       times);
}

template void save_snapshot<float>(Simulation<float>&, const io::Scene&, const std::string&,
                                   std::vector<long>&, std::vector<double>&);
template void save_snapshot<double>(Simulation<double>&, const io::Scene&, const std::string&,
                                    std::vector<long>&, std::vector<double>&);

template void save_checkpoint<float>(Simulation<float>&, const io::Scene&, const std::string&,
                                     bool);
template void save_checkpoint<double>(Simulation<double>&, const io::Scene&, const std::string&,
                                      bool);
template void restore_checkpoint<float>(Simulation<float>&, const io::Scene&, const std::string&);
template void restore_checkpoint<double>(Simulation<double>&, const io::Scene&, const std::string&);

} // namespace capflow::app
