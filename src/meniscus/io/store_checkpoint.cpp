#include "meniscus/io/store_checkpoint.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <type_traits>

namespace meniscus {
namespace {

std::string field_name(const char* name) { return std::string("particles.") + name; }

template <int Dim>
void check_values(const ParticleStore<Dim>& s, const std::string& source, int bodies) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char* bad = !s.position[i].allFinite()                         ? "a non-finite position"
                      : !s.velocity[i].allFinite()                       ? "a non-finite velocity"
                      : !(s.mass[i] > 0.0) || !std::isfinite(s.mass[i])  ? "a mass that is not positive"
                      : !(s.density[i] > 0.0) || !std::isfinite(s.density[i])
                          ? "a density that is not positive"
                      : s.surface[i] > 1                      ? "a surface flag other than 0 or 1"
                      : s.body[i] < 0 || s.body[i] >= bodies  ? "a body index outside the case's bodies"
                                                              : nullptr;
    if (bad != nullptr) {
      throw CheckpointError(source, fmt::format("particle {} (index {}) has {}", s.id[i], i, bad));
    }
  }
}

}  // namespace

template <int Dim>
void add_store_fields(const ParticleStore<Dim>& store, Checkpoint& checkpoint) {
  checkpoint.header["particles"] = store.size();
  checkpoint.header["owned"] = store.owned;
  store.for_each_field([&](const char* name, const auto& field) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    // Plain values: Eigen's fixed-size vectors and matrices are Dim (Dim^2) doubles in a row.
    static_assert(sizeof(T) % sizeof(std::uint8_t) == 0 && std::is_standard_layout_v<T>);
    CheckpointField f;
    f.name = field_name(name);
    f.element_bytes = sizeof(T);
    f.count = field.size();
    f.bytes.assign(reinterpret_cast<const char*>(field.data()), field.size() * sizeof(T));
    checkpoint.fields.push_back(std::move(f));
  });
}

template <int Dim>
ParticleStore<Dim> restore_store_fields(const Checkpoint& checkpoint, const std::string& source,
                                        int bodies) {
  const nlohmann::json& h = checkpoint.header;
  if (!h.contains("particles") || !h["particles"].is_number_unsigned() || !h.contains("owned") ||
      !h["owned"].is_number_unsigned()) {
    throw CheckpointError(source, "header lacks the particle counts");
  }
  const auto n = h["particles"].get<std::uint64_t>();
  const auto owned = h["owned"].get<std::uint64_t>();
  if (owned > n) throw CheckpointError(source, fmt::format("{} owned of {} particles", owned, n));
  ParticleStore<Dim> store;
  // Every field is checked against the file before the store is sized, so a count in the
  // header that the fields do not back is refused without allocating it.
  store.for_each_field([&](const char* name, auto& field) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    const CheckpointField* f = checkpoint.find(field_name(name));
    if (f == nullptr) throw CheckpointError(source, fmt::format("field '{}' is missing", field_name(name)));
    if (f->element_bytes != sizeof(T) || f->count != n) {
      throw CheckpointError(source, fmt::format("field '{}' holds {} elements of {} bytes, expected "
                                                "{} of {} ({}D)", f->name, f->count,
                                                f->element_bytes, n, sizeof(T), Dim));
    }
  });
  store.for_each_field([&](const char* name, auto& field) {
    using T = typename std::decay_t<decltype(field)>::value_type;
    const CheckpointField* f = checkpoint.find(field_name(name));
    field.resize(n);
    if (n > 0) std::memcpy(static_cast<void*>(field.data()), f->bytes.data(), n * sizeof(T));
  });
  store.owned = owned;
  check_values(store, source, bodies);
  return store;
}

template void add_store_fields<2>(const ParticleStore<2>&, Checkpoint&);
template void add_store_fields<3>(const ParticleStore<3>&, Checkpoint&);
template ParticleStore<2> restore_store_fields<2>(const Checkpoint&, const std::string&, int);
template ParticleStore<3> restore_store_fields<3>(const Checkpoint&, const std::string&, int);

}  // namespace meniscus
