#pragma once
// Neighbour search by cell-linked list (Hockney & Eastwood): particles binned into cubic cells
// of side >= the search radius, so each particle's neighbours lie in its own and the 3^Dim
// adjacent cells. Binning is a counting sort, O(N); the neighbour lists are compressed rows
// built in one parallel pass: each thread writes the rows of its own contiguous range of
// particles into its own buffer, kept between builds, and each row is found by its start and
// length there.
//
// Lists are built for the owned particles [0, owned) and reach into every particle [0, n),
// ghosts included. A particle is not its own neighbour. Within a row, neighbours appear in cell
// scan order, which makes every sum over neighbours independent of the thread count.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "meniscus/core/vector.hpp"

namespace meniscus {

template <int Dim>
class CellList {
 public:
  using V = Vec<Dim>;

  // Largest number of cells the grid may hold, as a multiple of the particle count (plus a
  // floor), so a stray particle far away cannot make the grid eat the memory.
  static constexpr std::size_t kMaxCellsPerParticle = 64;

  // Bins `positions` and builds the neighbour rows of the first `owned` of them: every j != i
  // with |x_i - x_j| < radius.
  void build(std::span<const V> positions, std::size_t owned, double radius);
  // The same rows for a radius no larger than `wider`'s, taken from its rows (built on these
  // `positions`) rather than from a cell scan: a wider row holds every candidate already, and
  // is a few times shorter than the 3^Dim cells (the 3D head-on collision's lists stage 3.37 ->
  // 2.56 s). Rows keep `wider`'s order. No binning is kept (cell_order() is empty).
  void build_within(const CellList& wider, std::span<const V> positions, double radius);

  double radius() const { return radius_; }
  std::size_t owned() const { return row_begin_.size(); }

  // Neighbours of particle i.
  std::span<const std::uint32_t> neighbours(std::size_t i) const {
    return {row_begin_[i], row_count_[i]};
  }
  std::size_t total_pairs() const { return total_pairs_; }
  // Length of the longest row (to size per-row scratch once).
  std::size_t longest_row() const {
    std::size_t longest = 0;
    for (const auto count : row_count_) longest = longest < count ? count : longest;
    return longest;
  }

  // Particle indices sorted by cell (scan order); a permutation for memory-locality reordering.
  // Empty after build_within.
  const std::vector<std::uint32_t>& cell_order() const { return sorted_; }

  std::size_t bytes() const;

 private:
  void bin(std::span<const V> positions, double radius);
  // Fills the rows of [0, owned) thread by thread: row(i, out) writes particle i's row at `out`
  // (room for at most room(i) entries) and returns its length.
  template <class Room, class Row>
  void fill_rows(std::size_t owned, Room&& room, Row&& row);
  // Calls visit(begin, end) for each range of sorted_ that holds candidates of particle i.
  template <class Visit>
  void for_each_candidate_range(std::size_t i, Visit&& visit) const;

  double radius_ = 0.0;
  double cell_size_ = 0.0;
  V origin_ = V::Zero();
  Eigen::Matrix<std::int64_t, Dim, 1> dims_;
  std::vector<std::uint32_t> cell_of_;     // per particle
  std::vector<std::uint32_t> cell_start_;  // per cell + 1, into sorted_
  std::vector<std::uint32_t> sorted_;      // particle indices grouped by cell
  std::vector<V> sorted_position_;         // positions in the same order: candidates stream
  std::vector<const std::uint32_t*> row_begin_;  // per owned particle, into a thread's buffer
  std::vector<std::uint32_t> row_count_;
  std::vector<std::vector<std::uint32_t>> thread_rows_;  // per-thread buffers, kept between builds
  std::size_t total_pairs_ = 0;
};

}  // namespace meniscus
