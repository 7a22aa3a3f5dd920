#include "meniscus/core/particles.hpp"

namespace meniscus {
namespace {

template <class T>
void apply_order(std::vector<T>& field, const std::vector<std::size_t>& order,
                 std::vector<T>& scratch) {
  scratch.resize(field.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = field[order[k]];
  for (std::size_t k = order.size(); k < field.size(); ++k) scratch[k] = field[k];
  field.swap(scratch);  // the old buffer becomes the scratch for the next field of this type
}

template <class T>
std::size_t field_bytes(const std::vector<T>& field) {
  return field.capacity() * sizeof(T);
}

}  // namespace

template <int Dim>
void ParticleStore<Dim>::permute(const std::vector<std::size_t>& order,
                                 PermutationScratch<Dim>& s) {
  apply_order(position, order, s.vectors);
  apply_order(velocity, order, s.vectors);
  apply_order(mass, order, s.scalars);
  apply_order(density, order, s.scalars);
  apply_order(position0, order, s.vectors);
  apply_order(velocity0, order, s.vectors);
  apply_order(density0, order, s.scalars);
  apply_order(pressure, order, s.scalars);
  apply_order(volume, order, s.scalars);
  apply_order(pressure_term, order, s.scalars);
  apply_order(inv_density2, order, s.scalars);
  apply_order(acceleration, order, s.vectors);
  apply_order(position_rate, order, s.vectors);
  apply_order(density_rate, order, s.scalars);
  apply_order(body_force, order, s.vectors);
  apply_order(stress, order, s.matrices);
  apply_order(surface, order, s.flags);
  apply_order(normal, order, s.vectors);
  apply_order(curvature, order, s.scalars);
  apply_order(id, order, s.ids);
  apply_order(body, order, s.labels);
}

template <int Dim>
std::size_t ParticleStore<Dim>::bytes() const {
  return field_bytes(position) + field_bytes(velocity) + field_bytes(mass) +
         field_bytes(density) + field_bytes(position0) + field_bytes(velocity0) +
         field_bytes(density0) + field_bytes(density_rate) +
         field_bytes(pressure) + field_bytes(volume) + field_bytes(pressure_term) +
         field_bytes(inv_density2) + field_bytes(acceleration) + field_bytes(position_rate) +
         field_bytes(body_force) + field_bytes(stress) + field_bytes(surface) +
         field_bytes(normal) + field_bytes(curvature) + field_bytes(id) + field_bytes(body);
}

template struct ParticleStore<2>;
template struct ParticleStore<3>;

}  // namespace meniscus
