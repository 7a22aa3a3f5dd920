#include "meniscus/physics/connected_pieces.hpp"

#include <numeric>

namespace meniscus {

std::uint32_t ConnectedPieces::find(std::uint32_t i) {
  while (parent_[i] != i) {
    parent_[i] = parent_[parent_[i]];  // path halving
    i = parent_[i];
  }
  return i;
}

template <int Dim>
void ConnectedPieces::label(const CellList<Dim>& cells, std::size_t owned) {
  parent_.resize(owned);
  piece_.resize(owned);
  root_piece_.resize(owned);
  std::iota(parent_.begin(), parent_.end(), 0u);
  for (std::size_t i = 0; i < owned; ++i) {
    for (const std::uint32_t j : cells.neighbours(i)) {
      if (j >= owned || j < i) continue;  // each owned pair once; ghosts belong to other ranks
      const std::uint32_t a = find(static_cast<std::uint32_t>(i));
      const std::uint32_t b = find(j);
      // The smaller index becomes the root, so a piece's root is its smallest particle index.
      if (a < b) {
        parent_[b] = a;
      } else if (b < a) {
        parent_[a] = b;
      }
    }
  }
  count_ = 0;
  for (std::size_t i = 0; i < owned; ++i) {
    const std::uint32_t r = find(static_cast<std::uint32_t>(i));
    if (r == i) root_piece_[i] = static_cast<std::uint32_t>(count_++);
    piece_[i] = root_piece_[r];
  }
}

template void ConnectedPieces::label<2>(const CellList<2>&, std::size_t);
template void ConnectedPieces::label<3>(const CellList<3>&, std::size_t);

}  // namespace meniscus
