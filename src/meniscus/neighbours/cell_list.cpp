#include "meniscus/neighbours/cell_list.hpp"

#include <fmt/format.h>

#include <algorithm>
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
  const double limit = static_cast<double>(std::max<std::size_t>(kMaxCellsPerParticle * n, std::size_t{1} << 21));
  if (cells > limit) {
    throw std::runtime_error(fmt::format(
        "neighbour search: particles spread over {:.3g} m, which would need {:.3g} cells of "
        "{:.3g} m (limit {:.3g}); a particle has probably escaped",
        (hi - lo).maxCoeff(), cells, cell_size_, limit));
  }
  const auto num_cells = static_cast<std::size_t>(cells);

  cell_of_.resize(n);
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
}

template <int Dim>
template <class Visit>
void CellList<Dim>::for_each_candidate(std::span<const V> positions, std::size_t i,
                                       Visit&& visit) const {
  Eigen::Matrix<std::int64_t, Dim, 1> c;
  std::uint32_t linear = cell_of_[i];
  for (int d = 0; d < Dim; ++d) {
    c[d] = linear % dims_[d];
    linear /= dims_[d];
  }
  const V xi = positions[i];
  const double r2 = radius_ * radius_;
  auto scan_cell = [&](std::int64_t cell) {
    for (std::uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
      const std::uint32_t j = sorted_[k];
      if (j == i) continue;
      if ((positions[j] - xi).squaredNorm() < r2) visit(j);
    }
  };
  if constexpr (Dim == 2) {
    for (std::int64_t y = std::max<std::int64_t>(c[1] - 1, 0); y <= std::min(c[1] + 1, dims_[1] - 1); ++y)
      for (std::int64_t x = std::max<std::int64_t>(c[0] - 1, 0); x <= std::min(c[0] + 1, dims_[0] - 1); ++x)
        scan_cell(y * dims_[0] + x);
  } else {
    for (std::int64_t z = std::max<std::int64_t>(c[2] - 1, 0); z <= std::min(c[2] + 1, dims_[2] - 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(c[1] - 1, 0); y <= std::min(c[1] + 1, dims_[1] - 1); ++y)
        for (std::int64_t x = std::max<std::int64_t>(c[0] - 1, 0); x <= std::min(c[0] + 1, dims_[0] - 1); ++x)
          scan_cell((z * dims_[1] + y) * dims_[0] + x);
  }
}

template <int Dim>
void CellList<Dim>::build(std::span<const V> positions, std::size_t owned, double radius) {
  if (!(radius > 0.0)) throw std::invalid_argument("neighbour search: radius must be > 0");
  if (positions.size() >= std::size_t{0xffffffffu}) {
    throw std::length_error("neighbour search: more than 2^32 particles");
  }
  bin(positions, radius);
  row_start_.resize(owned + 1);
  row_start_[0] = 0;
  // Pass 1: count each row.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < owned; ++i) {
    std::size_t count = 0;
    for_each_candidate(positions, i, [&](std::uint32_t) { ++count; });
    row_start_[i + 1] = count;
  }
  for (std::size_t i = 0; i < owned; ++i) row_start_[i + 1] += row_start_[i];
  // Grow with headroom so that later steps (slightly denser) do not reallocate.
  if (neighbours_.capacity() < row_start_[owned]) neighbours_.reserve(row_start_[owned] * 5 / 4);
  neighbours_.resize(row_start_[owned]);
  // Pass 2: fill each row.
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < owned; ++i) {
    std::size_t k = row_start_[i];
    for_each_candidate(positions, i, [&](std::uint32_t j) { neighbours_[k++] = j; });
  }
}

template <int Dim>
std::size_t CellList<Dim>::bytes() const {
  return cell_of_.capacity() * 4 + cell_start_.capacity() * 4 + sorted_.capacity() * 4 +
         row_start_.capacity() * sizeof(std::size_t) + neighbours_.capacity() * 4;
}

template class CellList<2>;
template class CellList<3>;

}  // namespace meniscus
