#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "meniscus/neighbours/cell_list.hpp"

namespace meniscus {

// Connected pieces of fluid: two particles belong to the same piece when they are neighbours
// in the lists. Union-find over the pairs, run serially so that the labels (the smallest index
// of each piece) and every per-piece sum are independent of the thread count.
class ConnectedPieces {
 public:
  template <int Dim>
  void label(const CellList<Dim>& cells, std::size_t owned);
  // Piece of particle i, in [0, count()).
  std::uint32_t piece(std::size_t i) const { return piece_[i]; }
  std::size_t count() const { return count_; }

 private:
  std::uint32_t find(std::uint32_t i);
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> piece_;
  std::vector<std::uint32_t> root_piece_;
  std::size_t count_ = 0;
};

}  // namespace meniscus
