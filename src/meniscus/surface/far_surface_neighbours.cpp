#include "meniscus/surface/far_surface_neighbours.hpp"

#include <algorithm>

namespace meniscus {

template <int Dim>
void FarSurfaceNeighbours<Dim>::build(const ParticleStore<Dim>& store, double reach) {
  position_.clear();
  index_.clear();
  slot_.assign(store.size(), 0);
  std::size_t owned_surface = 0;
  for (const bool ghosts : {false, true}) {
    for (std::size_t i = ghosts ? store.owned : 0; i < (ghosts ? store.size() : store.owned); ++i) {
      if (!store.surface[i]) continue;
      slot_[i] = static_cast<std::uint32_t>(position_.size());
      position_.push_back(store.position[i]);
      index_.push_back(static_cast<std::uint32_t>(i));
    }
    if (!ghosts) owned_surface = position_.size();
  }
  cells_.build(position_, owned_surface, reach);
}

template <int Dim>
std::size_t FarSurfaceNeighbours<Dim>::longest_row() const {
  return cells_.longest_row();
}

template <int Dim>
std::span<const std::uint32_t> FarSurfaceNeighbours<Dim>::extend(
    std::size_t i, std::span<const std::uint32_t> row, std::span<const Vec<Dim>> positions,
    double list_radius, std::vector<std::uint32_t>& merged) const {
  const double list_radius2 = list_radius * list_radius;
  merged.assign(row.begin(), row.end());
  for (const std::uint32_t k : cells_.neighbours(slot_[i])) {
    const std::uint32_t j = index_[k];
    if ((positions[j] - positions[i]).squaredNorm() >= list_radius2) merged.push_back(j);
  }
  return merged;
}

template class FarSurfaceNeighbours<2>;
template class FarSurfaceNeighbours<3>;

}  // namespace meniscus
