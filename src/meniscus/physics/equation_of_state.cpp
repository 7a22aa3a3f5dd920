#include "meniscus/physics/equation_of_state.hpp"

#include <cmath>

namespace meniscus {

double compression_energy_per_mass(double rho, double rest_density, double sound_speed) {
  return sound_speed * sound_speed * (std::log(rho / rest_density) + rest_density / rho - 1.0);
}

}  // namespace meniscus
