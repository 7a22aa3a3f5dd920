#include "meniscus/io/vtu_writer.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "meniscus/core/version.hpp"
#include "meniscus/io/atomic_file.hpp"

namespace meniscus {
namespace {

// The raw blocks are copied from memory as they are; the header declares LittleEndian.
static_assert(std::endian::native == std::endian::little,
              "VTU writer assumes a little-endian host");

enum class Scalar { kFloat64, kInt64, kUInt8 };

const char* vtk_type_name(Scalar s) {
  switch (s) {
    case Scalar::kFloat64:
      return "Float64";
    case Scalar::kInt64:
      return "Int64";
    case Scalar::kUInt8:
      return "UInt8";
  }
  return "";
}

std::size_t scalar_bytes(Scalar s) { return s == Scalar::kUInt8 ? 1 : 8; }

struct ArraySpec {
  const char* name;
  Scalar scalar;
  int components;
};

// Writes fixed-size values into a buffer sized once in advance: no reallocation, no per-value
// bounds checks, so 10^6 particles take a few tens of milliseconds.
class Cursor {
 public:
  explicit Cursor(char* at) : at_(at) {}
  template <class T>
  void put(const T& value) {
    std::memcpy(at_, &value, sizeof(T));
    at_ += sizeof(T);
  }
  void put_bytes(const void* data, std::size_t n) {
    if (n != 0) std::memcpy(at_, data, n);
    at_ += n;
  }
  char* at() const { return at_; }

 private:
  char* at_;
};

template <int Dim>
void put_vec3(Cursor& out, const Vec<Dim>& v) {
  out.put(v[0]);
  out.put(v[1]);
  if constexpr (Dim == 3) {
    out.put(v[2]);
  } else {
    out.put(0.0);  // ParaView points are always 3D
  }
}

template <int Dim, class Get>
void put_vec3_array(Cursor& out, std::size_t n, Get get) {
  out.put<std::uint64_t>(n * 3 * sizeof(double));
  for (std::size_t i = 0; i < n; ++i) put_vec3<Dim>(out, get(i));
}

template <class T>
void put_scalar_array(Cursor& out, const std::vector<T>& field, std::size_t n) {
  out.put<std::uint64_t>(n * sizeof(T));
  out.put_bytes(field.data(), n * sizeof(T));
}

// XML comments may not contain "--"; the case name is free text from the user.
std::string comment_safe(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '-' && !out.empty() && out.back() == '-') out += ' ';
    out += c;
  }
  if (!out.empty() && out.back() == '-') out += ' ';
  return out;
}

// VTK's ascii String array: each character as its code, every string terminated by 0.
void append_string_field(std::string& xml, const char* name, std::string_view value) {
  fmt::format_to(std::back_inserter(xml),
                 "      <DataArray type=\"String\" Name=\"{}\" NumberOfTuples=\"1\" "
                 "format=\"ascii\">",
                 name);
  for (unsigned char c : value) fmt::format_to(std::back_inserter(xml), "{} ", c);
  xml += "0</DataArray>\n";
}

// Order of the appended blocks; point data first, then points, then cells.
constexpr ArraySpec kPointData[] = {
    {"velocity", Scalar::kFloat64, 3}, {"density", Scalar::kFloat64, 1},
    {"pressure", Scalar::kFloat64, 1}, {"surface", Scalar::kUInt8, 1},
    {"normal", Scalar::kFloat64, 3},   {"curvature", Scalar::kFloat64, 1},
    {"exposure", Scalar::kFloat64, 1},
    {"force", Scalar::kFloat64, 3},    {"body_force", Scalar::kFloat64, 3},
    {"id", Scalar::kInt64, 1},
};
constexpr ArraySpec kPoints = {"Points", Scalar::kFloat64, 3};
constexpr ArraySpec kCells[] = {
    {"connectivity", Scalar::kInt64, 1},
    {"offsets", Scalar::kInt64, 1},
    {"types", Scalar::kUInt8, 1},
};

}  // namespace

template <int Dim>
std::string vtu_document(const ParticleStore<Dim>& store, const FrameInfo& info) {
  const std::size_t n = store.owned;
  constexpr std::uint8_t kVtkVertex = 1;

  std::string xml;
  xml.reserve(4096);
  auto out = std::back_inserter(xml);
  fmt::format_to(out,
                 "<?xml version=\"1.0\"?>\n"
                 "<!-- Meniscus {} (git {}, {} build); case {}; step {}; time {:.17g} s -->\n"
                 "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                 "header_type=\"UInt64\">\n"
                 "  <UnstructuredGrid>\n"
                 "    <FieldData>\n"
                 "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
                 "format=\"ascii\">{:.17g}</DataArray>\n"
                 "      <DataArray type=\"Int64\" Name=\"Step\" NumberOfTuples=\"1\" "
                 "format=\"ascii\">{}</DataArray>\n",
                 kVersion, kGitRevision, kBuildType, comment_safe(info.case_name), info.step,
                 info.time, info.time, info.step);
  append_string_field(xml, "MeniscusVersion", kVersion);
  append_string_field(xml, "GitRevision", kGitRevision);
  append_string_field(xml, "BuildType", kBuildType);
  append_string_field(xml, "CaseName", info.case_name);
  fmt::format_to(out,
                 "    </FieldData>\n"
                 "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n"
                 "      <PointData Scalars=\"density\" Vectors=\"velocity\">\n",
                 n, n);

  std::uint64_t offset = 0;  // from the byte after '_'
  auto declare = [&](const ArraySpec& a, const char* indent) {
    fmt::format_to(out,
                   "{}<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" "
                   "format=\"appended\" offset=\"{}\"/>\n",
                   indent, vtk_type_name(a.scalar), a.name, a.components, offset);
    offset += sizeof(std::uint64_t) + n * a.components * scalar_bytes(a.scalar);
  };
  for (const ArraySpec& a : kPointData) declare(a, "        ");
  xml += "      </PointData>\n      <Points>\n";
  declare(kPoints, "        ");
  xml += "      </Points>\n      <Cells>\n";
  for (const ArraySpec& a : kCells) declare(a, "        ");
  xml +=
      "      </Cells>\n"
      "    </Piece>\n"
      "  </UnstructuredGrid>\n"
      "  <AppendedData encoding=\"raw\">\n"
      "   _";
  constexpr std::string_view kTail = "\n  </AppendedData>\n</VTKFile>\n";

  std::string doc;
  const std::size_t header_bytes = xml.size();
  doc.resize(header_bytes + offset + kTail.size());
  std::memcpy(doc.data(), xml.data(), header_bytes);
  Cursor c(doc.data() + header_bytes);

  put_vec3_array<Dim>(c, n, [&](std::size_t i) { return store.velocity[i]; });
  put_scalar_array(c, store.density, n);
  put_scalar_array(c, store.pressure, n);
  put_scalar_array(c, store.surface, n);
  put_vec3_array<Dim>(c, n, [&](std::size_t i) { return store.normal[i]; });
  put_scalar_array(c, store.curvature, n);
  put_scalar_array(c, store.exposure, n);
  // Newton's second law per particle: the net force the solver applied, in N.
  put_vec3_array<Dim>(
      c, n, [&](std::size_t i) -> Vec<Dim> { return store.mass[i] * store.acceleration[i]; });
  put_vec3_array<Dim>(c, n, [&](std::size_t i) { return store.body_force[i]; });
  put_scalar_array(c, store.id, n);

  put_vec3_array<Dim>(c, n, [&](std::size_t i) { return store.position[i]; });

  c.put<std::uint64_t>(n * sizeof(std::int64_t));
  for (std::size_t i = 0; i < n; ++i) c.put(static_cast<std::int64_t>(i));
  c.put<std::uint64_t>(n * sizeof(std::int64_t));
  for (std::size_t i = 0; i < n; ++i) c.put(static_cast<std::int64_t>(i + 1));
  c.put<std::uint64_t>(n);
  if (n != 0) std::memset(c.at(), kVtkVertex, n);
  c = Cursor(c.at() + n);

  c.put_bytes(kTail.data(), kTail.size());
  if (c.at() != doc.data() + doc.size()) {
    throw std::logic_error("vtu_document: declared offsets do not match the written blocks");
  }
  return doc;
}

template <int Dim>
void write_vtu(const std::filesystem::path& path, const ParticleStore<Dim>& store,
               const FrameInfo& info) {
  write_file_atomically(path, vtu_document(store, info));
}

template std::string vtu_document<2>(const ParticleStore<2>&, const FrameInfo&);
template std::string vtu_document<3>(const ParticleStore<3>&, const FrameInfo&);
template void write_vtu<2>(const std::filesystem::path&, const ParticleStore<2>&, const FrameInfo&);
template void write_vtu<3>(const std::filesystem::path&, const ParticleStore<3>&, const FrameInfo&);

}  // namespace meniscus
