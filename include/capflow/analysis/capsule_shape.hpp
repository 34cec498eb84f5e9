#pragma once
/// Observables of a deformed capsule from its nodes (host side, at sample times).

#include "capflow/core/vec3.hpp"
#include "capflow/membrane/constitutive.hpp"
#include "capflow/membrane/element.hpp"
#include "capflow/membrane/mesh.hpp"

#include <vector>

namespace capflow::analysis {

struct CapsuleShape {
    double volume = 0.0, area = 0.0;
    Vec3 centroid;                   ///< of the enclosed volume
    double semi_axes[3] = {};        ///< of the equivalent ellipsoid, descending
    double taylor_d12 = 0.0;         ///< (a1 - a2)/(a1 + a2), largest and smallest semi-axis
    double taylor_shear_plane = 0.0; ///< same in the plane normal to `plane_normal`
};

/// Volume, area, centroid, and the equivalent ellipsoid of the enclosed volume
/// (Ramanujan & Pozrikidis 1998): an ellipsoid of semi-axes a_k has the inertia
/// tensor I = V/5 diag(a2^2 + a3^2, ...), so a_k^2 = 5/(2V) (I_i + I_j - I_k) from
/// the eigenvalues I of the capsule's tensor (computed through the divergence
/// theorem over the triangles). taylor_shear_plane uses the 2-D second moments in the
/// plane normal to axis `plane_normal` (0 x, 1 y, 2 z): the D of shear-flow studies.
CapsuleShape measure_shape(const std::vector<Vec3>& x, const membrane::TriangleMesh& mesh,
                           int plane_normal = 0);

struct TensionStats {
    double t_iso_mean = 0.0; ///< deformed-area mean of (T1 + T2)/2
    double t_iso_max = 0.0;
    double t1_max = 0.0;
};

/// Principal tensions T1 >= T2 of every element from its stretches; statistics of
/// T_iso = (T1 + T2)/2. t1, t2 (optional) receive the per-element values.
TensionStats membrane_tensions(const std::vector<Vec3>& x, const membrane::TriangleMesh& mesh,
                               const std::vector<membrane::ReferenceElement>& reference,
                               const membrane::MembraneLaw& law, std::vector<double>* t1 = nullptr,
                               std::vector<double>* t2 = nullptr);

} // namespace capflow::analysis
