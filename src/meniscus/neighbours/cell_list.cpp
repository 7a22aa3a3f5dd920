#include "meniscus/neighbours/cell_list.hpp"

#include <fmt/format.h>

#include <omp.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace meniscus {

template <int Dim>
void CellList<Dim>::bin(std::span<const V> positions, double radius) {
  const std::size_t n = positions.size();
  radius_ = radius;
  cell_size_ = radius;
  V lo = V::Constant(0.0), hi = V::Constant(0.0);
  if (n > 0) {
    lo = positions[0];
    hi = positions[0];
    for (std::size_t i = 1; i < n; ++i) {
      lo = lo.cwiseMin(positions[i]);
      hi = hi.cwiseMax(positions[i]);
    }
  }
  if (!lo.allFinite() || !hi.allFinite()) {
    throw std::runtime_error("neighbour search: a particle position is not finite");
  }
  origin_ = lo;
  double cells = 1.0;
  for (int d = 0; d < Dim; ++d) {
    dims_[d] = static_cast<std::int64_t>((hi[d] - lo[d]) / cell_size_) + 1;
    cells *= static_cast<double>(dims_[d]);
  }
  // Cell numbers are stored as 32-bit indices: the grid may not outgrow them, however many
  // particles there are.
  const double limit = std::min(
      static_cast<double>(std::max<std::size_t>(kMaxCellsPerParticle * n, std::size_t{1} << 21)),
      static_cast<double>(std::numeric_limits<std::uint32_t>::max() - 1));
  if (cells > limit) {
    throw std::runtime_error(fmt::format(
        "neighbour search: particles spread over {:.3g} m, which would need {:.3g} cells of "
        "{:.3g} m (limit {:.3g}); a particle has probably escaped",
        (hi - lo).maxCoeff(), cells, cell_size_, limit));
  }
  const auto num_cells = static_cast<std::size_t>(cells);

  cell_of_.resize(n);
  // Headroom, so that a body drifting or stretching a little does not reallocate every step.
  if (cell_start_.capacity() < num_cells + 1) cell_start_.reserve((num_cells + 1) * 3 / 2);
  cell_start_.assign(num_cells + 1, 0);
  sorted_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t linear = 0;
    for (int d = Dim - 1; d >= 0; --d) {
      auto c = static_cast<std::int64_t>((positions[i][d] - origin_[d]) / cell_size_);
      c = std::clamp<std::int64_t>(c, 0, dims_[d] - 1);
      linear = linear * dims_[d] + c;
    }
    cell_of_[i] = static_cast<std::uint32_t>(linear);
  }
  // Counting sort by cell: stable, so particles keep their relative order inside a cell.
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  for (std::size_t c = 0; c < num_cells; ++c) cell_start_[c + 1] += cell_start_[c];
  // Fill using a moving cursor per cell; cell_start_ is restored afterwards.
  for (std::size_t i = 0; i < n; ++i) sorted_[cell_start_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
  for (std::size_t c = num_cells; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
  cell_start_[0] = 0;
  sorted_position_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k) sorted_position_[k] = positions[sorted_[k]];
}

template <int Dim>
template <class Visit>
void CellList<Dim>::for_each_candidate_range(std::size_t i, Visit&& visit) const {
  Eigen::Matrix<std::int64_t, Dim, 1> c;
  std::uint32_t linear = cell_of_[i];
  for (int d = 0; d < Dim; ++d) {
    c[d] = linear % dims_[d];
    linear /= dims_[d];
  }
  // The cells x-1..x+1 of one (y, z) row are consecutive in the sorted arrays: one range each.
  const std::int64_t x_lo = std::max<std::int64_t>(c[0] - 1, 0);
  const std::int64_t x_hi = std::min(c[0] + 1, dims_[0] - 1);
  auto row = [&](std::int64_t row_first_cell) {
    visit(cell_start_[row_first_cell], cell_start_[row_first_cell + (x_hi - x_lo) + 1]);
  };
  if constexpr (Dim == 2) {
    for (std::int64_t y = std::max<std::int64_t>(c[1] - 1, 0); y <= std::min(c[1] + 1, dims_[1] - 1); ++y)
      row(y * dims_[0] + x_lo);
  } else {
    for (std::int64_t z = std::max<std::int64_t>(c[2] - 1, 0); z <= std::min(c[2] + 1, dims_[2] - 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(c[1] - 1, 0); y <= std::min(c[1] + 1, dims_[1] - 1); ++y)
        row((z * dims_[1] + y) * dims_[0] + x_lo);
  }
}

template <int Dim>
template <class Room, class Row>
void CellList<Dim>::fill_rows(std::size_t owned, Room&& room, Row&& row) {
  row_begin_.resize(owned);
  row_count_.resize(owned);
  const auto max_threads = static_cast<std::size_t>(omp_get_max_threads());
  if (thread_rows_.size() < max_threads) thread_rows_.resize(max_threads);
  std::size_t total = 0;
#pragma omp parallel reduction(+ : total)
  {
    const auto threads = static_cast<std::size_t>(omp_get_num_threads());
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = owned * t / threads, hi = owned * (t + 1) / threads;
    // The buffer's size is its room; `used` entries hold rows. It only grows, so once the lists
    // have reached their size no build allocates.
    std::vector<std::uint32_t>& rows = thread_rows_[t];
    std::size_t used = 0;
    for (std::size_t i = lo; i < hi; ++i) {
      const std::size_t most = room(i);
      if (used + most > rows.size()) rows.resize(std::max(2 * rows.size(), used + most));
      const std::size_t count = row(i, rows.data() + used);
      row_count_[i] = static_cast<std::uint32_t>(count);
      used += count;
    }
    // Headroom for the next builds (compression adds pairs).
    if (rows.size() < used + used / 8) rows.resize(used + used / 4);
    // Pointers only once the buffer has stopped growing.
    const std::uint32_t* cursor = rows.data();
    for (std::size_t i = lo; i < hi; ++i) {
      row_begin_[i] = cursor;
      cursor += row_count_[i];
    }
    total += used;
  }
  total_pairs_ = total;
}

template <int Dim>
void CellList<Dim>::build(std::span<const V> positions, std::size_t owned, double radius) {
  if (!(radius > 0.0)) throw std::invalid_argument("neighbour search: radius must be > 0");
  if (positions.size() >= std::size_t{0xffffffffu}) {
    throw std::length_error("neighbour search: more than 2^32 particles");
  }
  bin(positions, radius);
  const double r2 = radius_ * radius_;
  fill_rows(
      owned,
      [&](std::size_t i) {
        std::size_t candidates = 0;
        for_each_candidate_range(i, [&](std::uint32_t b, std::uint32_t e) { candidates += e - b; });
        return candidates;
      },
      [&](std::size_t i, std::uint32_t* out) {
        const V xi = positions[i];
        std::size_t used = 0;
        // Every candidate is written and kept only when it is a neighbour: no branch to
        // mispredict on the distance test, which passes for a small fraction of the candidates.
        for_each_candidate_range(i, [&](std::uint32_t b, std::uint32_t e) {
          for (std::uint32_t k = b; k < e; ++k) {
            const std::uint32_t j = sorted_[k];
            out[used] = j;
            used += static_cast<std::size_t>(((sorted_position_[k] - xi).squaredNorm() < r2) &
                                             (j != i));
          }
        });
        return used;
      });
}

template <int Dim>
void CellList<Dim>::build_within(const CellList& wider, std::span<const V> positions,
                                 double radius) {
  if (!(radius > 0.0)) throw std::invalid_argument("neighbour search: radius must be > 0");
  if (radius > wider.radius_) {
    throw std::invalid_argument(fmt::format(
        "neighbour search: rows of radius {:.6g} cannot be taken from rows of radius {:.6g}",
        radius, wider.radius_));
  }
  radius_ = radius;
  cell_size_ = 0.0;
  cell_of_.clear();
  cell_start_.clear();
  sorted_.clear();
  sorted_position_.clear();
  const double r2 = radius * radius;
  fill_rows(
      wider.owned(), [&](std::size_t i) { return std::size_t{wider.row_count_[i]}; },
      [&](std::size_t i, std::uint32_t* out) {
        const V xi = positions[i];
        std::size_t used = 0;
        for (const std::uint32_t j : wider.neighbours(i)) {
          out[used] = j;
          used += static_cast<std::size_t>((positions[j] - xi).squaredNorm() < r2);
        }
        return used;
      });
}

template <int Dim>
std::size_t CellList<Dim>::bytes() const {
  std::size_t buffers = 0;
  for (const auto& rows : thread_rows_) buffers += rows.capacity() * 4;  // room, not only rows
  return cell_of_.capacity() * 4 + cell_start_.capacity() * 4 + sorted_.capacity() * 4 +
         sorted_position_.capacity() * sizeof(V) + row_begin_.capacity() * sizeof(void*) +
         row_count_.capacity() * 4 + buffers;
}

template class CellList<2>;
template class CellList<3>;

}  // namespace meniscus
