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
  for_each_field([&](const char*, auto& field) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    if constexpr (std::is_same_v<T, Vec<Dim>>) {
      apply_order(field, order, s.vectors);
    } else if constexpr (std::is_same_v<T, Mat<Dim>>) {
      apply_order(field, order, s.matrices);
    } else if constexpr (std::is_same_v<T, double>) {
      apply_order(field, order, s.scalars);
    } else if constexpr (std::is_same_v<T, std::uint8_t>) {
      apply_order(field, order, s.flags);
    } else if constexpr (std::is_same_v<T, std::int64_t>) {
      apply_order(field, order, s.ids);
    } else {
      static_assert(std::is_same_v<T, std::int32_t>, "a field type without permutation scratch");
      apply_order(field, order, s.labels);
    }
  });
}

template <int Dim>
std::size_t ParticleStore<Dim>::bytes() const {
  std::size_t total = 0;
  for_each_field([&total](const char*, const auto& field) { total += field_bytes(field); });
  return total;
}

template struct ParticleStore<2>;
template struct ParticleStore<3>;

}  // namespace meniscus
