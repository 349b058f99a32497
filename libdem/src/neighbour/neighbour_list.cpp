#include "dem/neighbour/neighbour_list.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "dem/core/error.h"

namespace dem {

namespace {
// The tangential spring is the displacement of the first partner relative to the second, so it
// changes sign when the order of the pair flips.
ContactHistory flipped(ContactHistory h) {
  h.tangential_displacement_m = -h.tangential_displacement_m;
  return h;
}

template <class T>
void release(std::vector<T>& v) {
  std::vector<T>().swap(v);
}

template <class T>
std::size_t heap_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

NeighbourList::NeighbourList(double skin_m) : skin_m_(skin_m) {
  if (!(skin_m > 0.0)) throw InputError("neighbour.skin = " + std::to_string(skin_m) + ": must be > 0 m");
}

bool NeighbourList::needs_rebuild(const ParticleStore& p) const {
  if (!matches_layout(p)) return true;
  for (std::uint32_t k = 0; k < p.size(); ++k)
    if (moved_too_far(k, p.position_m[k])) return true;
  return false;
}

void NeighbourList::rebuild(const ParticleStore& p, const std::vector<std::unique_ptr<Wall>>& walls,
                            double time_s, int threads) {
  // now_index[k]: dense index now of the particle that was at k at the last build (a reorder of
  // the store since then has moved it; matched by stable id).
  std::vector<std::uint32_t> now_index(id_at_build_.size());
  if (matches_layout(p))
    std::iota(now_index.begin(), now_index.end(), 0u);
  else
    for (std::size_t k = 0; k < now_index.size(); ++k) now_index[k] = p.index_of(id_at_build_[k]);

  carry_pair_histories(p, now_index, threads);
  build_wall_candidates(p, walls, time_s, now_index);
  position_at_build_m_ = p.position_m;
  id_at_build_ = p.id;
  layout_version_at_build_ = p.layout_version();
  ++rebuild_count_;
  // The scratch of a build is as large as the lists: give it back (allocating it again at each
  // rebuild costs 1-2% of a mill run's samples, in page faults).
  release(found_);
  release(kept_);
  release(kept_start_);
  release(wall_points_);
  release(all_indices_);
}

void NeighbourList::carry_pair_histories(const ParticleStore& p, const std::vector<std::uint32_t>& now_index,
                                         int threads) {
  // The touching pairs of the last build, by their first partner now: O(1) look-up per new pair.
  const std::size_t n = p.size();
  kept_start_.assign(n + 2, 0);
  for (std::size_t u = 0; u < pairs_.size(); ++u)
    if (pair_touching_[u]) ++kept_start_[std::min(now_index[pairs_[u].i], now_index[pairs_[u].j]) + 2];
  for (std::size_t k = 2; k < kept_start_.size(); ++k) kept_start_[k] += kept_start_[k - 1];
  kept_.resize(kept_start_.back());
  for (std::size_t u = 0; u < pairs_.size(); ++u) {
    if (!pair_touching_[u]) continue;
    const std::uint32_t a = now_index[pairs_[u].i], b = now_index[pairs_[u].j];
    const ContactHistory& h = pair_histories_[u];
    kept_[kept_start_[std::min(a, b) + 1]++] = a < b ? Kept{b, h} : Kept{a, flipped(h)};
  }
  // kept_start_[k] .. kept_start_[k + 1] now holds the kept pairs whose first partner is k.

  grid_.find_pairs(p, skin_m_, found_, threads);
  pairs_.resize(found_.size());
  pair_touching_.assign(found_.size(), 0);
  pair_histories_.assign(found_.size(), ContactHistory{});
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t u = 0; u < found_.size(); ++u) {
    const IndexPair& f = found_[u];
    pairs_[u] = {f.i, f.j};
    for (std::uint32_t e = kept_start_[f.i]; e < kept_start_[f.i + 1]; ++e)
      if (kept_[e].partner == f.j) {
        pair_touching_[u] = 1;
        pair_histories_[u] = kept_[e].history;
        break;
      }
  }
}

void NeighbourList::build_wall_candidates(const ParticleStore& p, const std::vector<std::unique_ptr<Wall>>& walls,
                                          double time_s, const std::vector<std::uint32_t>& now_index) {
  wall_candidates_.resize(walls.size());
  const std::size_t n = p.size();
  all_indices_.resize(n);
  std::iota(all_indices_.begin(), all_indices_.end(), 0u);
  wall_points_.resize(n);
  std::vector<WallCandidate> old;
  std::vector<const ContactHistory*> kept(walls.empty() ? 0 : n);
  for (std::size_t w = 0; w < walls.size(); ++w) {
    std::vector<WallCandidate>& list = wall_candidates_[w];
    old.swap(list);
    std::fill(kept.begin(), kept.end(), nullptr);
    for (const WallCandidate& c : old)
      if (c.touching) kept[now_index[c.i]] = &c.history;
    walls[w]->nearest_points(p.position_m, all_indices_, time_s, wall_points_);
    list.clear();
    for (std::uint32_t k = 0; k < n; ++k) {
      if (p.motion[k] == Motion::prescribed || wall_points_[k].distance_m >= p.radius_m[k] + skin_m_) continue;
      WallCandidate c{k, false, {}};
      if (kept[k]) {
        c.touching = true;
        c.history = *kept[k];
      }
      list.push_back(c);
    }
  }
}

std::vector<std::uint32_t> NeighbourList::spatial_order(const ParticleStore& p) {
  std::vector<std::uint32_t> order;
  grid_.cell_order(p, skin_m_, order);
  return order;
}

std::size_t NeighbourList::memory_bytes() const {
  std::size_t bytes = heap_bytes(found_) + heap_bytes(pairs_) + heap_bytes(pair_touching_) +
                      heap_bytes(pair_histories_) + heap_bytes(position_at_build_m_) +
                      heap_bytes(id_at_build_) + heap_bytes(kept_start_) + heap_bytes(kept_) +
                      heap_bytes(wall_points_) + heap_bytes(all_indices_) + grid_.memory_bytes();
  for (const auto& list : wall_candidates_) bytes += heap_bytes(list);
  return bytes;
}

}  // namespace dem
