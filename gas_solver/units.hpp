// blast::gas — strong density types (docs/PHYSICS.md §1.6).
//
// The Cook law (eq. 33) is written with the density in g/cm³; the rest of blastsim works in
// SI (kg/m³). Fed kg/m³ where g/cm³ is meant, the co-volume term exp(-0.4 rho) vanishes and
// the law silently becomes an ideal gas (786 MPa instead of 2.0 GPa at 850 kg/m³). Both
// densities are therefore distinct types with explicit constructors: a plain double or a
// Density_kg_m3 cannot reach a function that takes Density_g_cm3; the only way across is
// to_g_cm3(), called at the EOS boundary.
#pragma once

namespace blast::gas {

/// A density in kg/m³ (SI; what the solver stores).
struct Density_kg_m3 {
  constexpr explicit Density_kg_m3(double v) : value(v) {}
  double value;
};

/// A density in g/cm³ (the unit of the Cook co-volume law only).
struct Density_g_cm3 {
  constexpr explicit Density_g_cm3(double v) : value(v) {}
  double value;
};

/// The one conversion: 1 kg/m³ = 1e-3 g/cm³.
inline constexpr double kGcm3PerKgm3 = 1e-3;
constexpr Density_g_cm3 to_g_cm3(Density_kg_m3 rho) {
  return Density_g_cm3{rho.value * kGcm3PerKgm3};
}

}  // namespace blast::gas
