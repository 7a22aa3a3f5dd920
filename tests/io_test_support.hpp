#pragma once
// Shared helpers for the I/O tests: a scratch folder per test and reproducible particle stores.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "meniscus/core/particles.hpp"

namespace meniscus::io_test {

// A fresh folder under the system temporary directory, removed with its contents afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "meniscus_io_" + std::to_string(::getpid());
    if (info != nullptr) name += std::string("_") + info->test_suite_name() + "_" + info->name();
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// `owned` particles with every written field set to distinct seeded values, followed by
// `ghosts` ghost copies holding obviously wrong values (writers must skip them).
template <int Dim>
ParticleStore<Dim> random_store(std::size_t owned, std::size_t ghosts, unsigned seed = 7) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&] {
    Vec<Dim> v;
    for (int d = 0; d < Dim; ++d) v[d] = u(rng);
    return v;
  };
  ParticleStore<Dim> s;
  s.resize(owned + ghosts);
  s.owned = owned;
  for (std::size_t i = 0; i < owned + ghosts; ++i) {
    const bool ghost = i >= owned;
    s.position[i] = 1e-3 * vec();
    s.velocity[i] = 0.1 * vec();
    s.mass[i] = 1e-4 * (1.5 + u(rng));
    s.density[i] = ghost ? -1.0 : 1000.0 + u(rng);
    s.pressure[i] = 100.0 * u(rng);
    s.acceleration[i] = 10.0 * vec();
    s.body_force[i] = 1e3 * vec();
    s.surface[i] = (i % 3 == 0) ? 1 : 0;
    s.normal[i] = vec().normalized();
    s.curvature[i] = 1e3 * u(rng);
    s.exposure[i] = u(rng) + 1.0;
    s.id[i] = ghost ? -1 : static_cast<std::int64_t>(1000 + 7 * i);
  }
  return s;
}

}  // namespace meniscus::io_test
