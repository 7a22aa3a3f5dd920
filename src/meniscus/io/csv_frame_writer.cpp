#include "meniscus/io/csv_frame_writer.hpp"

#include <fmt/format.h>

#include <iterator>

#include "meniscus/io/atomic_file.hpp"

namespace meniscus {
namespace {

template <int Dim>
void append_vec(fmt::memory_buffer& out, const Vec<Dim>& v) {
  for (int d = 0; d < Dim; ++d) fmt::format_to(std::back_inserter(out), ",{:.17g}", v[d]);
}

}  // namespace

template <int Dim>
std::string csv_frame(const ParticleStore<Dim>& store) {
  fmt::memory_buffer out;
  // About 20 characters per number: one reservation for the whole frame.
  out.reserve(72 + store.owned * (4 * Dim + 7) * 20);
  if constexpr (Dim == 2) {
    fmt::format_to(std::back_inserter(out),
                   "id,x,y,vx,vy,density,pressure,surface,curvature,nx,ny,exposure\n");
  } else {
    fmt::format_to(std::back_inserter(out),
                   "id,x,y,z,vx,vy,vz,density,pressure,surface,curvature,nx,ny,nz,exposure\n");
  }
  for (std::size_t i = 0; i < store.owned; ++i) {
    fmt::format_to(std::back_inserter(out), "{}", store.id[i]);
    append_vec<Dim>(out, store.position[i]);
    append_vec<Dim>(out, store.velocity[i]);
    fmt::format_to(std::back_inserter(out), ",{:.17g},{:.17g},{},{:.17g}", store.density[i],
                   store.pressure[i], static_cast<unsigned>(store.surface[i]), store.curvature[i]);
    append_vec<Dim>(out, store.normal[i]);
    fmt::format_to(std::back_inserter(out), ",{:.17g}", store.exposure[i]);
    out.push_back('\n');
  }
  return fmt::to_string(out);
}

template <int Dim>
void write_csv_frame(const std::filesystem::path& path, const ParticleStore<Dim>& store) {
  write_file_atomically(path, csv_frame(store));
}

template std::string csv_frame<2>(const ParticleStore<2>&);
template std::string csv_frame<3>(const ParticleStore<3>&);
template void write_csv_frame<2>(const std::filesystem::path&, const ParticleStore<2>&);
template void write_csv_frame<3>(const std::filesystem::path&, const ParticleStore<3>&);

}  // namespace meniscus
