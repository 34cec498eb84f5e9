#include "capflow/analysis/capsule_shape.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace capflow::analysis {

CapsuleShape measure_shape(const std::vector<Vec3>& x, const membrane::TriangleMesh& mesh,
                           int plane_normal)
{
    CapsuleShape s;
    // Moments about a reference point near the capsule (the node mean) to keep the
    // tetrahedra small: volume, first and second moments of the enclosed region.
    Vec3 origin;
    for (const Vec3& v : x)
        origin += v;
    origin *= 1.0 / static_cast<double>(x.size());
    double volume = 0.0, area = 0.0;
    Vec3 first;
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    for (const auto& t : mesh.triangles) {
        const Vec3 a = x[t[0]] - origin, b = x[t[1]] - origin, c = x[t[2]] - origin;
        const double v = dot(a, cross(b, c)) / 6.0; // signed tetrahedron (origin, a, b, c)
        volume += v;
        area += 0.5 * norm(cross(b - a, c - a));
        first += (v / 4.0) * (a + b + c);
        // Tetrahedron with a vertex at the origin: int x_i x_j dV =
        // V/20 (sum_p p_i p_j + (sum_p p)_i (sum_p p)_j), p over a, b, c.
        const Eigen::Vector3d pa(a.x, a.y, a.z), pb(b.x, b.y, b.z), pc(c.x, c.y, c.z);
        const Eigen::Vector3d sum = pa + pb + pc;
        second += (v / 20.0) * (pa * pa.transpose() + pb * pb.transpose() + pc * pc.transpose() +
                                sum * sum.transpose());
    }
    s.volume = volume;
    s.area = area;
    const Vec3 centre = (1.0 / volume) * first;
    s.centroid = origin + centre;
    const Eigen::Vector3d cv(centre.x, centre.y, centre.z);
    const Eigen::Matrix3d central = second - volume * cv * cv.transpose(); // int r r dV
    // Inertia tensor I = int (r^2 delta - r r) dV.
    const Eigen::Matrix3d inertia = central.trace() * Eigen::Matrix3d::Identity() - central;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(inertia);
    const Eigen::Vector3d i = solver.eigenvalues();
    double axes[3];
    for (int k = 0; k < 3; ++k) {
        const double a2 = 2.5 / volume * (i.sum() - 2.0 * i[k]);
        axes[k] = std::sqrt(std::max(a2, 0.0));
    }
    std::sort(axes, axes + 3, [](double p, double q) { return p > q; });
    std::copy(axes, axes + 3, s.semi_axes);
    s.taylor_d12 = (axes[0] - axes[2]) / (axes[0] + axes[2]);
    // In a plane: an ellipse of semi-axes a, b has int r r dV with in-plane eigenvalues
    // proportional to a^2, b^2 (the third axis factors out).
    const int p = (plane_normal + 1) % 3, q = (plane_normal + 2) % 3;
    Eigen::Matrix2d plane;
    plane << central(p, p), central(p, q), central(q, p), central(q, q);
    const Eigen::Vector2d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(plane).eigenvalues();
    const double l = std::sqrt(std::max(e[1], 0.0)), b = std::sqrt(std::max(e[0], 0.0));
    s.taylor_shear_plane = (l - b) / (l + b);
    return s;
}

TensionStats membrane_tensions(const std::vector<Vec3>& x, const membrane::TriangleMesh& mesh,
                               const std::vector<membrane::ReferenceElement>& reference,
                               const membrane::MembraneLaw& law, std::vector<double>* t1,
                               std::vector<double>* t2)
{
    TensionStats s;
    double weighted = 0.0, total_area = 0.0;
    if (t1)
        t1->resize(mesh.triangles.size());
    if (t2)
        t2->resize(mesh.triangles.size());
    for (std::size_t e = 0; e < mesh.triangles.size(); ++e) {
        const auto& t = mesh.triangles[e];
        const membrane::ElementStrain strain =
            membrane::element_strain(reference[e], x[t[0]], x[t[1]], x[t[2]]);
        const double tension1 = membrane::principal_tension(law, strain.eta1, strain.eta2);
        const double tension2 = membrane::principal_tension(law, strain.eta2, strain.eta1);
        const double iso = 0.5 * (tension1 + tension2);
        const double deformed_area = reference[e].area * strain.eta1 * strain.eta2;
        weighted += iso * deformed_area;
        total_area += deformed_area;
        s.t_iso_max = e == 0 ? iso : std::max(s.t_iso_max, iso);
        s.t1_max = e == 0 ? tension1 : std::max(s.t1_max, tension1);
        if (t1)
            (*t1)[e] = tension1;
        if (t2)
            (*t2)[e] = tension2;
    }
    s.t_iso_mean = weighted / total_area;
    return s;
}

} // namespace capflow::analysis
