// blast::gas::Params — the numerical and physical constants of the porous-flow gas model, as
// resolved from the scene section gas (gas_solver/schema.cpp declares the keys, taking their
// defaults from here, with unit and doc). Plain data so that the tests can build a model
// without a scene file.
#pragma once

#include <limits>

namespace blast::gas {

enum class ElementPorosity { Min, Mean };  ///< porosity of an element for eq. 16
enum class HForm { ClosedForm, Gauss };    ///< eq. 30 (corrected) or eq. 27 by Gauss
/// The work dW of step 8, item 2: p dVp with (p_old + p)/2 or the paper's p_old, or the work
/// along the gas's isentrope (gas_solver/eos/isentrope.hpp). Isentropic is not a scene choice:
/// step 8 takes it at a node where p dVp has no root or a slope below 1/2 (docs/GAS.md).
enum class Work { MidPoint, FirstOrder, Isentropic };
enum class Step8Solver { Newton, FixedPoint };
/// Specific energy carried by the mass flux: eq. 32's element mean, or each element's
/// outflowing nodes' own (upwind; keeps U >= 0, docs/GAS.md).
enum class EnergyFlux { Upwind, ElementMean };

/// The kernel of step 8's row Newton (the same results bit for bit; Auto: AVX2 when the CPU
/// has it, else SSE2). Not a scene key: for the tests and the benchmark.
enum class RowKernel { Auto, Avx2, Sse2, Scalar };

struct Step8Options {
  Step8Solver solver = Step8Solver::Newton;
  RowKernel row_kernel = RowKernel::Auto;
  double tolerance = 1e-12;  ///< relative, on g(p) = p - P(rho(p), T(p))
  int max_iterations = 100;
};

/// lambda of eq. 34 (Pa; Table 1): the scene's gas.solid_compressibility by default.
inline constexpr double kSolidCompressibility = 1.2e10;

struct Params {
  double permeability_max = 3e-8;       ///< K_max, m²/(Pa s) (mu_g = 1 folded in, as the paper)
  double porosity_floor = 1e-3;         ///< the pore volume never falls below floor * V
  double inv_lambda = 1.0 / kSolidCompressibility;  ///< 1/lambda of eq. 34, 1/Pa; 0: incompressible solid
  double ambient_pressure = 101325.0;   ///< Pa
  double ambient_temperature = 293.15;  ///< K
  bool open_boundary = false;           ///< open: boundary nodes held at the ambient state
  ElementPorosity element_porosity = ElementPorosity::Min;
  HForm h_form = HForm::ClosedForm;
  Work work = Work::MidPoint;
  EnergyFlux energy_flux = EnergyFlux::Upwind;
  Step8Options step8{};
  /// mu of the gas, Pa s: divides the cracks' permeability (m²) into a mobility. 3e-5: hot
  /// CO2/H2O/N2 products near 1500-2000 K (docs/CRACK-FLOW.md §4)
  double viscosity = 3e-5;
  /// Caps an element's crack mobility where its diffusion over one element would outrun
  /// sound: K <= (Vp/V) a / (rho c_e) (docs/CRACK-FLOW.md §3)
  bool crack_acoustic_limit = true;
  /// Limits the crack line element's positive off-diagonals (its links of negative
  /// conductance) so that the explicit update keeps M >= 0 (docs/CRACK-FLOW.md §3). Not a
  /// scene key: off in the tests of the raw Galerkin matrix.
  bool crack_m_matrix = true;
};

}  // namespace blast::gas
