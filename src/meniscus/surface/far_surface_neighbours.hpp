#pragma once
// Surface neighbours beyond the simulation's neighbour lists. The interface fits that reach
// further than the kernel support (the 3D MLS to 3h or 4h, the 2D least-squares fit to 3h) need
// only the surface particles out there; lists that long for every particle would multiply the
// cost of every pair loop, so the surface particles get a list of their own.
#include <cstdint>
#include <span>
#include <vector>

#include "meniscus/core/particles.hpp"
#include "meniscus/neighbours/cell_list.hpp"

namespace meniscus {

template <int Dim>
class FarSurfaceNeighbours {
 public:
  // Collects the surface particles of `store` (owned first, then ghosts) and lists, for each
  // owned one, the others closer than `reach`.
  void build(const ParticleStore<Dim>& store, double reach);

  // Length of the longest surface row (to size the merged rows once).
  std::size_t longest_row() const;

  // `row` (the particle's own neighbour list) followed by its surface neighbours that `row`
  // cannot hold, those at or beyond `list_radius`, in `merged` (capacity reused). i must be a
  // surface particle of the store given to build().
  std::span<const std::uint32_t> extend(std::size_t i, std::span<const std::uint32_t> row,
                                        std::span<const Vec<Dim>> positions, double list_radius,
                                        std::vector<std::uint32_t>& merged) const;

 private:
  CellList<Dim> cells_;
  std::vector<Vec<Dim>> position_;   // surface particles, owned first
  std::vector<std::uint32_t> index_;  // their indices in the store
  std::vector<std::uint32_t> slot_;   // store index -> slot in position_
};

}  // namespace meniscus
