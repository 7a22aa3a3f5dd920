#pragma once
// Predictor-corrector (Monaghan 1989), the paper's time integration. With a^n, u^n the
// acceleration and XSPH position rate at the start of the step:
//   predictor  x* = x^n + dt/2 u^n,          v* = v^n + dt/2 a^n
//   (evaluate a*, u* at the predicted state)
//   corrector  v^{n+1/2} = v^n + dt/2 a*,    x^{n+1/2} = x^n + dt/2 (v^{n+1/2} + du*)
//              x^{n+1} = 2 x^{n+1/2} - x^n,  v^{n+1} = 2 v^{n+1/2} - v^n
// du* = u* - v* is the XSPH correction of the predicted state. The corrected half-step velocity
// drives the position, as in Monaghan's scheme; the final doubling is written as one update
// (x^n + dt (...)), which is the same formula with less round-off.
#include "meniscus/core/particles.hpp"

namespace meniscus {

// integrate_density: the density is a state variable too (continuity density), advanced by the
// same two stages from store.density_rate.
template <int Dim>
void predict_half_step(ParticleStore<Dim>& store, double dt, bool integrate_density = false);

template <int Dim>
void correct_full_step(ParticleStore<Dim>& store, double dt, bool integrate_density = false);

}  // namespace meniscus
