#pragma once
// The artificial sound speed c of the weakly compressible equation of state (Eq 5), derived
// from the case's own scales when the case does not give it (docs/method.md, "Sound speed").
//
// Weak compressibility holds while the density varies by at most about 1 %: with
// p = c^2 (rho - rho0), a pressure p needs c^2 >= p / (0.01 rho0), and a flow of speed U
// (dynamic pressure rho U^2) needs c >= 10 U (Monaghan 1994, J. Comput. Phys. 110; Morris, Fox
// & Zhu 1997, J. Comput. Phys. 136). The speeds here are the bodies' own at the start and the
// capillary speed at the particle scale: the largest capillary pressure a discretisation of
// spacing dx holds is that of a feature one spacing in radius (a corner, an edge, the neck of
// two drops that touch), sigma / dx, and it drives flows of sqrt(sigma / (rho0 dx)).
#include "meniscus/case/case.hpp"

namespace meniscus {

// c = kSoundSpeedPerFlowSpeed x the largest speed scale: Mach 0.1, density within 1 %.
inline constexpr double kSoundSpeedPerFlowSpeed = 10.0;

struct SoundSpeedScales {
  double body_speed = 0.0;       // m/s, the fastest point of any body at t = 0
  double capillary_speed = 0.0;  // m/s, sqrt(sigma / (rho0 dx))
  double largest() const { return body_speed > capillary_speed ? body_speed : capillary_speed; }
  double sound_speed() const { return kSoundSpeedPerFlowSpeed * largest(); }
};

// The scales of a read case (bodies, fluid and spacing set).
SoundSpeedScales sound_speed_scales(const Case& c);

// The fastest point of body b at t = 0: |velocity| plus the spin's and the strain's speed at
// the point farthest from its centre.
double body_speed(const BodySpec& b);

}  // namespace meniscus
