#pragma once
// Particle store: one array per field (structure of arrays).
//
// Indices [0, owned) are the particles this process integrates; [owned, size()) are ghost
// (halo) copies that a later MPI decomposition fills from neighbouring ranks. Physics loops
// compute over owned particles and read neighbours from all of them, so adding ghosts needs no
// change to the physics.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meniscus/core/vector.hpp"

namespace meniscus {

// Buffers reused by ParticleStore::permute so that reordering in the time loop allocates nothing
// after the first time.
template <int Dim>
struct PermutationScratch {
  std::vector<Vec<Dim>> vectors;
  std::vector<Mat<Dim>> matrices;
  std::vector<double> scalars;
  std::vector<std::uint8_t> flags;
  std::vector<std::int64_t> ids;
  std::vector<std::int32_t> labels;

  std::size_t bytes() const {
    return vectors.capacity() * sizeof(Vec<Dim>) + matrices.capacity() * sizeof(Mat<Dim>) +
           scalars.capacity() * sizeof(double) + flags.capacity() + ids.capacity() * 8 +
           labels.capacity() * 4;
  }
};

template <int Dim>
struct ParticleStore {
  using V = Vec<Dim>;

  // State integrated in time.
  std::vector<V> position;
  std::vector<V> velocity;
  std::vector<double> mass;
  std::vector<double> density;
  // Predictor-corrector state: position, velocity (and density, when it is integrated) at the
  // start of the step.
  std::vector<V> position0;
  std::vector<V> velocity0;
  std::vector<double> density0;

  // Derived each evaluation.
  std::vector<double> pressure;
  std::vector<double> volume;          // m / rho, read by every pair loop
  std::vector<double> pressure_term;   // p / rho^2 (Eq 3)
  std::vector<double> inv_density2;    // 1 / rho^2 (Eq 3, viscous term)
  std::vector<V> acceleration;
  std::vector<V> position_rate;   // dx/dt after the XSPH correction (Eq 4)
  std::vector<double> density_rate;  // d rho / dt (continuity density only)
  std::vector<V> body_force;      // per-particle force per unit volume, N/m^dim (Eq 3, f)
  std::vector<Mat<Dim>> stress;   // viscous stress tensor tau (Eq 6)

  // Free surface (set by detection; normal and curvature by reconstruction).
  std::vector<std::uint8_t> surface;
  std::vector<V> normal;          // outward unit normal
  std::vector<double> curvature;  // signed total curvature, 1/m

  // Identity that survives reordering, and the body each particle was created in.
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> body;

  std::size_t owned = 0;  // particles integrated here; the rest are ghosts

  std::size_t size() const { return position.size(); }
  std::size_t ghosts() const { return size() - owned; }

  // Resizes every field; new particles get zeroed derived fields.
  void resize(std::size_t n) {
    position.resize(n, V::Zero());
    velocity.resize(n, V::Zero());
    mass.resize(n, 0.0);
    density.resize(n, 0.0);
    position0.resize(n, V::Zero());
    velocity0.resize(n, V::Zero());
    density0.resize(n, 0.0);
    pressure.resize(n, 0.0);
    volume.resize(n, 0.0);
    pressure_term.resize(n, 0.0);
    inv_density2.resize(n, 0.0);
    acceleration.resize(n, V::Zero());
    position_rate.resize(n, V::Zero());
    density_rate.resize(n, 0.0);
    body_force.resize(n, V::Zero());
    stress.resize(n, Mat<Dim>::Zero());
    surface.resize(n, 0);
    normal.resize(n, V::Zero());
    curvature.resize(n, 0.0);
    id.resize(n, 0);
    body.resize(n, 0);
  }

  // Appends one owned particle (ghosts must not exist yet).
  void add(const V& x, const V& v, double m, double rho, std::int32_t body_index) {
    const std::size_t i = size();
    resize(i + 1);
    position[i] = x;
    velocity[i] = v;
    mass[i] = m;
    density[i] = rho;
    id[i] = static_cast<std::int64_t>(i);
    body[i] = body_index;
    owned = i + 1;
  }

  // Applies a permutation of the owned particles: new index k takes old index order[k].
  void permute(const std::vector<std::size_t>& order, PermutationScratch<Dim>& scratch);

  // Bytes held by the particle arrays (for memory reports).
  std::size_t bytes() const;
};

}  // namespace meniscus
