#pragma once
/// Hyperelastic membrane laws as functions of the strain invariants
/// I1 = eta1^2 + eta2^2 - 2 and I2 = eta1^2 eta2^2 - 1 (eta_i principal stretches).
///
/// Skalak (Skalak et al. 1973): w/Gs = (I1^2 + 2 I1 - 2 I2 + C I2^2) / 4, area dilation
/// modulus Ks = Gs (1 + 2C). Neo-Hookean (zero thickness, incompressible material):
/// w/Gs = (I1 - 1 + 1/(I2 + 1)) / 2. Gs is the shear modulus (Es = 3 Gs in the
/// convention of some references).

#include "capflow/core/config.hpp"

#include <cmath>

namespace capflow::membrane {

enum class LawKind : int { skalak = 0, neo_hookean = 1 };

struct MembraneLaw {
    LawKind kind = LawKind::skalak;
    double shear_modulus = 1.0; ///< Gs (lattice units: force per length)
    double skalak_c = 100.0;    ///< C of the Skalak law (unused for neo-Hookean)
};

/// Energy density w per reference area.
CAPFLOW_HD inline double strain_energy_density(const MembraneLaw& law, double i1, double i2)
{
    const double gs = law.shear_modulus;
    if (law.kind == LawKind::skalak)
        return 0.25 * gs * (i1 * i1 + 2.0 * i1 - 2.0 * i2 + law.skalak_c * i2 * i2);
    return 0.5 * gs * (i1 - 1.0 + 1.0 / (i2 + 1.0));
}

/// dw/dI1 and dw/dI2.
struct EnergyDerivatives {
    double d_i1, d_i2;
};

CAPFLOW_HD inline EnergyDerivatives energy_derivatives(const MembraneLaw& law, double i1, double i2)
{
    const double gs = law.shear_modulus;
    if (law.kind == LawKind::skalak)
        return {0.5 * gs * (i1 + 1.0), 0.5 * gs * (law.skalak_c * i2 - 1.0)};
    const double j2 = i2 + 1.0;
    return {0.5 * gs, -0.5 * gs / (j2 * j2)};
}

/// Principal Cauchy tension (force per deformed length) along eta_i, the other
/// stretch being eta_j: tau_i = (1/eta_j) dw/d eta_i.
///   Skalak:       tau_i/Gs = (eta_i/eta_j) [eta_i^2 - 1 + C eta_j^2 (eta_i^2 eta_j^2 - 1)]
///   neo-Hookean:  tau_i/Gs = (eta_i/eta_j) [1 - 1/(eta_i^4 eta_j^2)]
/// The Skalak form is the derivative of the energy above; the paper's Eq. (2.2) omits
/// the factor eta_j^2 of the C term (it coincides with this one at small strain).
CAPFLOW_HD inline double principal_tension(const MembraneLaw& law, double eta_i, double eta_j)
{
    const double gs = law.shear_modulus, ratio = eta_i / eta_j;
    const double ei2 = eta_i * eta_i, ej2 = eta_j * eta_j;
    if (law.kind == LawKind::skalak)
        return gs * ratio * (ei2 - 1.0 + law.skalak_c * ej2 * (ei2 * ej2 - 1.0));
    return gs * ratio * (1.0 - 1.0 / (ei2 * ei2 * ej2));
}

} // namespace capflow::membrane
