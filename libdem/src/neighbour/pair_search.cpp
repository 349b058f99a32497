#include "dem/neighbour/pair_search.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "dem/neighbour/cell_radius_bound.h"

namespace dem {

namespace {
bool close_enough(const ParticleStore& p, std::uint32_t i, std::uint32_t j, double skin_m) {
  if (p.motion[i] == Motion::prescribed && p.motion[j] == Motion::prescribed) return false;
  const double reach = p.radius_m[i] + p.radius_m[j] + skin_m;
  return (p.position_m[i] - p.position_m[j]).squaredNorm() < reach * reach;
}
}  // namespace

void find_pairs_brute_force(const ParticleStore& p, double skin_m, std::vector<IndexPair>& out) {
  out.clear();
  const auto n = static_cast<std::uint32_t>(p.size());
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (close_enough(p, i, j, skin_m)) out.push_back({i, j});
}

// Along the slowest axis the cells form layers, and the force pass reads a particle's partners in
// the next layer a whole layer further on in the store: the layer a particle lies in is its
// window, and at the cut between two threads' regions, the part of the bed both threads read. A
// particle's layer holds sum(c_s^2) / n particles on average over the layers s along an axis: the
// axis where that is smallest runs slowest, the one where it is largest fastest (ties keep x, y,
// z). A bed 7 times longer than wide (tests/bench/long_box_bed.json) then takes 0.93 of the time
// of z-major layers on two threads, 0.98 on one; the reference mill, whose upright layers hold
// 0.6 times as many balls as its horizontal ones, the same time (docs/performance-history.md,
// "Twenty-first session").
void CellGrid::choose_axis_order(const Eigen::Vector3i& dims, const std::vector<Eigen::Vector3i>& cell_coordinates) {
  double crowding[3];
  for (int a = 0; a < 3; ++a) {
    std::vector<double> in_layer(static_cast<std::size_t>(dims[a]), 0.0);
    for (const Eigen::Vector3i& c : cell_coordinates) in_layer[static_cast<std::size_t>(c[a])] += 1.0;
    crowding[a] = 0.0;
    for (double count : in_layer) crowding[a] += count * count;
  }
  axes_[0] = 0;
  axes_[1] = 1;
  axes_[2] = 2;
  std::stable_sort(axes_, axes_ + 3, [&](int a, int b) { return crowding[a] > crowding[b]; });
}

void CellGrid::bin(const ParticleStore& p, double skin_m, bool choose_axes, bool split_large) {
  const auto n = static_cast<std::uint32_t>(p.size());
  const BallBounds bounds = ball_bounds(p);
  const Vec3 lo = bounds.low_m, extent = bounds.high_m - bounds.low_m;
  const double r_max = bounds.radius_largest_m;
  bound_radius_m_ = cell_radius_bound_m(p.radius_m, bounds, skin_m);
  largest_radius_m_ = r_max;
  Eigen::Index longest = 0;
  extent.maxCoeff(&longest);
  sweep_axis_ = static_cast<int>(longest);
  // Cell edge at least one interaction range of the balls held; grow it if the box would need
  // too many cells.
  double edge = 2.0 * bound_radius_m_ + skin_m;
  // Counted in double: a ball flung far away (an unstable run, a scene without walls) must grow
  // the edge, not overflow the count.
  auto cells_along = [&](double e) { return Vec3((extent / e).array().floor() + 1.0); };
  Vec3 along = cells_along(edge);
  while (along.prod() > 8.0 * n + 64) {
    edge *= 1.26;
    along = cells_along(edge);
  }
  const Eigen::Vector3i dims = along.cast<int>();
  const std::size_t cell_count = static_cast<std::size_t>(dims.x()) * dims.y() * dims.z();
  origin_m_ = lo;
  inverse_edge_per_m_ = 1.0 / edge;
  std::vector<Eigen::Vector3i> cell_coordinates(n);
  for (std::uint32_t k = 0; k < n; ++k)
    cell_coordinates[k] =
        ((p.position_m[k] - lo) * inverse_edge_per_m_).array().floor().cast<int>().min(dims.array() - 1);
  if (choose_axes) choose_axis_order(dims, cell_coordinates);
  for (int k = 0; k < 3; ++k) dims_[k] = dims[axes_[k]];
  auto cell_index = [&](const Eigen::Vector3i& c) {
    return static_cast<std::uint32_t>((static_cast<std::size_t>(c[axes_[2]]) * dims_[1] + c[axes_[1]]) * dims_[0] +
                                      c[axes_[0]]);
  };

  // Counting sort into cells; sorted_ lists the particles cell by cell, ascending index within a
  // cell. The large balls, ascending index, are then ordered by cell.
  const bool any_large = split_large && bound_radius_m_ < r_max;
  std::vector<std::uint32_t> cell_of_particle(n);
  cell_start_.assign(cell_count + 2, 0);
  large_.clear();
  for (std::uint32_t k = 0; k < n; ++k) {
    cell_of_particle[k] = cell_index(cell_coordinates[k]);
    if (any_large && p.radius_m[k] > bound_radius_m_)
      large_.push_back(k);
    else
      ++cell_start_[cell_of_particle[k] + 2];
  }
  for (std::size_t c = 2; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  sorted_.resize(n - large_.size());
  for (std::uint32_t k = 0; k < n; ++k)
    if (!any_large || p.radius_m[k] <= bound_radius_m_) sorted_[cell_start_[cell_of_particle[k] + 1]++] = k;
  cell_start_.pop_back();  // cell_start_[c] .. cell_start_[c + 1]: the particles of cell c
  std::stable_sort(large_.begin(), large_.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return cell_of_particle[a] < cell_of_particle[b]; });
  large_cell_.resize(large_.size());
  for (std::size_t q = 0; q < large_.size(); ++q) large_cell_[q] = cell_of_particle[large_[q]];
}

void CellGrid::sort_large_for_sweep(const ParticleStore& p) {
  // Along the box's longest side most pairs of large balls lie too far apart to be tested.
  std::vector<std::uint32_t> order(large_.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const double xa = p.position_m[large_[a]][sweep_axis_], xb = p.position_m[large_[b]][sweep_axis_];
    return xa < xb || (xa == xb && a < b);
  });
  large_by_sweep_.resize(large_.size());
  sweep_rank_.resize(large_.size());
  for (std::uint32_t s = 0; s < order.size(); ++s) {
    large_by_sweep_[s] = large_[order[s]];
    sweep_rank_[order[s]] = s;
  }
}

void CellGrid::find_pairs(const ParticleStore& p, double skin_m, std::vector<IndexPair>& out, int threads) {
  out.clear();
  if (p.size() < 2) return;
  bin(p, skin_m, false, true);
  if (!large_.empty()) sort_large_for_sweep(p);
  const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  if (threads <= 1) {
    find_pairs_in_cells(p, skin_m, 0, cells, out);
    return;
  }
  // Each thread searches a contiguous range of cells holding about equal numbers of particles
  // (the cells of a mill's bounding box are far from equally full). Thread 0 writes into out,
  // the others into parts joined after it in cell order.
  found_by_thread_.resize(threads - 1);
  const std::size_t n = p.size();
  auto first_cell = [&](int t) -> std::size_t {
    if (t == threads) return cells;
    const auto particles_before = static_cast<std::uint32_t>(n * t / threads);
    return std::lower_bound(cell_start_.begin(), cell_start_.begin() + cells, particles_before) - cell_start_.begin();
  };
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int t = 0; t < threads; ++t) {
    std::vector<IndexPair>& part = t == 0 ? out : found_by_thread_[t - 1];
    part.clear();
    find_pairs_in_cells(p, skin_m, first_cell(t), first_cell(t + 1), part);
  }
  std::size_t total = out.size();
  for (const auto& part : found_by_thread_) total += part.size();
  if (out.capacity() < total) out.reserve(total + total / 16);  // reserve(total) would reallocate at each growth
  for (auto& part : found_by_thread_) {
    out.insert(out.end(), part.begin(), part.end());
    std::vector<IndexPair>().swap(part);  // scratch of half the list: 16 B per ball on two threads
  }
}

void CellGrid::find_pairs_in_cells(const ParticleStore& p, double skin_m, std::size_t first, std::size_t last,
                                   std::vector<IndexPair>& out) const {
  const int nx = dims_[0], ny = dims_[1], nz = dims_[2];
  // Half stencil: each cell against itself and the 13 neighbours that come after it, so every
  // pair of cells is visited once. Cells next to each other along the fastest axis are next to
  // each other in sorted_, so the 13 are 5 runs of particles: the cell itself with the next one,
  // the 3 cells of the next row, and 3 rows of 3 in the next layer.
  // The arrays as local pointers (the stores into `out` may alias anything), and each test
  // without a branch on its outcome (in the reference mill 17% of the pairs tested are candidates,
  // unpredictably): every pair tested is written, and the end moves on past the candidates.
  const Vec3* position = p.position_m.data();
  const double* radius = p.radius_m.data();
  const Motion* motion = p.motion.data();
  const std::uint32_t* sorted = sorted_.data();
  const std::uint32_t* start = cell_start_.data();
  std::size_t found = out.size();
  IndexPair* written = out.data();
  auto make_room = [&](std::size_t tests) {
    out.resize(found + tests);
    written = out.data();
  };
  // The test of close_enough, term for term, of a against the balls listed at [from, to).
  auto test_run = [&](std::uint32_t a, double radius_a, const Vec3& x_a, bool prescribed_a, const std::uint32_t* listed,
                      std::uint32_t from, std::uint32_t to) {
    for (std::uint32_t t = from; t < to; ++t) {
      const std::uint32_t b = listed[t];
      const double reach = radius_a + radius[b] + skin_m;
      const bool candidate = (x_a - position[b]).squaredNorm() < reach * reach &&
                             !(prescribed_a && motion[b] == Motion::prescribed);
      written[found] = {std::min(a, b), std::max(a, b)};
      found += candidate;
    }
  };
  // Large ball q (of large_) against the balls of the cells its reach covers, and against the
  // large balls after it along the sweep whose centres lie within reach along it.
  auto test_large = [&](std::size_t q) {
    const std::uint32_t a = large_[q];
    const double radius_a = radius[a];
    const Vec3 x_a = position[a];
    const bool prescribed_a = motion[a] == Motion::prescribed;
    const double reach = radius_a + bound_radius_m_ + skin_m;
    int low[3], high[3];
    for (int k = 0; k < 3; ++k) {
      auto cell_at = [&](double coordinate_m) {
        const double cell = std::floor((coordinate_m - origin_m_[axes_[k]]) * inverse_edge_per_m_);
        return static_cast<int>(std::clamp(cell, 0.0, static_cast<double>(dims_[k] - 1)));
      };
      low[k] = cell_at(x_a[axes_[k]] - reach);
      high[k] = cell_at(x_a[axes_[k]] + reach);
    }
    for (int z = low[2]; z <= high[2]; ++z)
      for (int y = low[1]; y <= high[1]; ++y) {
        const std::size_t row = (static_cast<std::size_t>(z) * ny + y) * nx;
        const std::uint32_t from = start[row + low[0]], to = start[row + high[0] + 1];
        make_room(to - from);
        test_run(a, radius_a, x_a, prescribed_a, sorted, from, to);
      }
    const double sweep_reach = radius_a + largest_radius_m_ + skin_m;
    const auto sweep_first = static_cast<std::uint32_t>(sweep_rank_[q] + 1);
    auto sweep_last = sweep_first;
    while (sweep_last < large_by_sweep_.size() &&
           position[large_by_sweep_[sweep_last]][sweep_axis_] - x_a[sweep_axis_] < sweep_reach)
      ++sweep_last;
    make_room(sweep_last - sweep_first);
    test_run(a, radius_a, x_a, prescribed_a, large_by_sweep_.data(), sweep_first, sweep_last);
  };
  // The first large ball whose centre lies in a cell of this range.
  std::size_t next_large = static_cast<std::size_t>(
      std::lower_bound(large_cell_.begin(), large_cell_.end(), static_cast<std::uint32_t>(first)) - large_cell_.begin());
  for (std::size_t cell = first; cell < last; ++cell) {
    for (; next_large < large_.size() && large_cell_[next_large] == cell; ++next_large) test_large(next_large);
    const std::uint32_t begin = start[cell], end = start[cell + 1];
    if (begin == end) continue;
    // The cell's coordinates along axes_[0] (fastest), axes_[1] and axes_[2].
    const int x = static_cast<int>(cell % nx), y = static_cast<int>(cell / nx % ny), z = static_cast<int>(cell / nx / ny);
    // Runs [first, last) of sorted_: the next row's and the next layer's, each 3 cells along the
    // fastest axis.
    std::uint32_t run_first[4], run_last[4];
    int runs = 0;
    const int x_low = std::max(x - 1, 0), x_high = std::min(x + 1, nx - 1);
    auto add_row = [&](int yy, int zz) {
      if (yy < 0 || yy >= ny || zz >= nz) return;
      const std::size_t row = (static_cast<std::size_t>(zz) * ny + yy) * nx;
      run_first[runs] = start[row + x_low];
      run_last[runs] = start[row + x_high + 1];
      runs += run_first[runs] < run_last[runs];
    };
    add_row(y + 1, z);
    for (int dy = -1; dy <= 1; ++dy) add_row(y + dy, z + 1);
    // This cell's later particles and the next cell's along the fastest axis, one run.
    const std::uint32_t own_last = x + 1 < nx ? start[cell + 2] : end;
    std::size_t tested = own_last - begin;
    for (int r = 0; r < runs; ++r) tested += run_last[r] - run_first[r];
    make_room(std::size_t{end - begin} * tested);
    for (std::uint32_t s = begin; s < end; ++s) {
      const std::uint32_t a = sorted[s];
      const double radius_a = radius[a];
      const Vec3 x_a = position[a];
      const bool prescribed_a = motion[a] == Motion::prescribed;
      test_run(a, radius_a, x_a, prescribed_a, sorted, s + 1, own_last);
      for (int r = 0; r < runs; ++r) test_run(a, radius_a, x_a, prescribed_a, sorted, run_first[r], run_last[r]);
    }
    out.resize(found);
  }
  out.resize(found);
}

void CellGrid::cell_order(const ParticleStore& p, double skin_m, std::vector<std::uint32_t>& out) {
  out.resize(p.size());
  if (p.empty()) return;
  bin(p, skin_m, true, false);
  out = sorted_;
}

std::size_t CellGrid::memory_bytes() const {
  return (cell_start_.capacity() + sorted_.capacity() + large_.capacity() + large_cell_.capacity() +
          large_by_sweep_.capacity() + sweep_rank_.capacity()) *
         sizeof(std::uint32_t);
}

}  // namespace dem
