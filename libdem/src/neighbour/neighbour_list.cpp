#include "dem/neighbour/neighbour_list.h"

#include <algorithm>
#include <exception>
#include <numeric>
#include <span>
#include <string>

#include "dem/core/buffer_room.h"
#include "dem/core/error.h"

namespace dem {

namespace {
// The tangential spring is the displacement of the first partner relative to the second, so it
// changes sign when the order of the pair flips.
ContactHistory flipped(ContactHistory h) {
  h.tangential_displacement_m = -h.tangential_displacement_m;
  return h;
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
  build_wall_candidates(p, walls, time_s, now_index, threads);
  position_at_build_m_ = p.position_m;
  id_at_build_ = p.id;
  layout_version_at_build_ = p.layout_version();
  ++rebuild_count_;
  // The carry-over's scratch (48 B per touching pair) is given back: kept, it would take the
  // densest bed over 1 KiB per ball, and building it again, page faults included, takes 0.5-0.7 ms
  // per rebuild of the reference case. From 32 MiB on it comes on huge pages (HugePageAllocator):
  // on 4 KiB pages, 48 MB of it took a rebuild of 200,000 balls 3.5 times as long. (The pairs and
  // the history blocks are kept, with room to grow: in the reference case a reallocated history
  // list, a slot per candidate then, 2.7 MB, cost 8-13 ms per rebuild in page faults.)
  decltype(kept_)().swap(kept_);
}

void NeighbourList::carry_pair_histories(const ParticleStore& p, const std::vector<std::uint32_t>& now_index,
                                         int threads) {
  // The touching pairs of the last force evaluation, by their first partner now: O(1) look-up
  // per new pair.
  const std::size_t n = p.size();
  kept_start_.assign(n + 2, 0);
  for (std::size_t b = 0; b < histories_.block_count(); ++b)
    for (const std::uint32_t u : histories_.touching(b))
      ++kept_start_[std::min(now_index[pairs_[u].i], now_index[pairs_[u].j]) + 2];
  for (std::size_t k = 2; k < kept_start_.size(); ++k) kept_start_[k] += kept_start_[k - 1];
  kept_.resize(kept_start_.back());
  for (std::size_t b = 0; b < histories_.block_count(); ++b) {
    const std::span<const std::uint32_t> touching = histories_.touching(b);
    for (std::size_t r = 0; r < touching.size(); ++r) {
      const std::uint32_t a = now_index[pairs_[touching[r]].i], c = now_index[pairs_[touching[r]].j];
      const ContactHistory h = histories_.history(b, r);
      kept_[kept_start_[std::min(a, c) + 1]++] = a < c ? Kept{c, h} : Kept{a, flipped(h)};
    }
  }
  // kept_start_[k] .. kept_start_[k + 1] now holds the kept pairs whose first partner is k.

  // The old list is no longer needed: the new one is found in its place, about as long.
  fit_room_with_headroom(pairs_, pairs_.size());
  grid_.find_pairs(p, skin_m_, pairs_, threads);
  histories_.reset(pairs_.size());
  // Block by block, each on one thread: a block's records are its own.
#pragma omp parallel num_threads(threads) if (threads > 1)
  {
    std::vector<std::uint32_t> touching, kept_entry;
#pragma omp for schedule(static)
    for (std::size_t b = 0; b < histories_.block_count(); ++b) {
      const std::size_t first = b * histories_.block_candidates();
      const std::size_t last = std::min(pairs_.size(), first + histories_.block_candidates());
      touching.clear();
      kept_entry.clear();
      for (std::size_t u = first; u < last; ++u) {
        const PairCandidate f = pairs_[u];
        for (std::uint32_t e = kept_start_[f.i]; e < kept_start_[f.i + 1]; ++e)
          if (kept_[e].partner == f.j) {
            touching.push_back(static_cast<std::uint32_t>(u));
            kept_entry.push_back(e);
            break;
          }
      }
      histories_.renew(b, touching.data(), touching.size());
      for (std::size_t r = 0; r < touching.size(); ++r) histories_.set_history(b, r, kept_[kept_entry[r]].history);
      histories_.settle(b);
    }
  }
}

void NeighbourList::build_wall_candidates(const ParticleStore& p, const std::vector<std::unique_ptr<Wall>>& walls,
                                          double time_s, const std::vector<std::uint32_t>& now_index, int threads) {
  wall_candidates_.resize(walls.size());
  if (walls.empty()) return;
  const std::size_t n = p.size();
  // Particles are tested in chunks, on the threads, with a chunk's worth of wall points each
  // (not one per particle: 56 B per ball), and flagged; the list is then written in index order.
  constexpr std::size_t chunk = 1024;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  wall_flag_.resize(n);
  std::vector<WallCandidate> old;
  std::vector<std::pair<std::uint32_t, const ContactHistory*>> kept;  // touching, by index now
  for (std::size_t w = 0; w < walls.size(); ++w) {
    std::vector<WallCandidate>& list = wall_candidates_[w];
    old.swap(list);
    kept.clear();
    for (const WallCandidate& c : old)
      if (c.touching) kept.emplace_back(now_index[c.i], &c.history);
    std::sort(kept.begin(), kept.end());

    std::exception_ptr error;
#pragma omp parallel num_threads(threads) if (threads > 1 && chunks > 1)
    {
      std::vector<std::uint32_t> indices;
      std::vector<WallPoint> points;
#pragma omp for schedule(static)
      for (std::size_t b = 0; b < chunks; ++b) {
        const std::size_t first = b * chunk, last = std::min(n, first + chunk);
        indices.resize(last - first);
        std::iota(indices.begin(), indices.end(), static_cast<std::uint32_t>(first));
        points.resize(indices.size());
        try {
          walls[w]->nearest_points(p.position_m, indices, time_s, points);
        } catch (...) {
#pragma omp critical(dem_wall_candidates_error)
          if (!error) error = std::current_exception();
          continue;
        }
        for (std::size_t k = first; k < last; ++k)
          wall_flag_[k] = p.motion[k] != Motion::prescribed && points[k - first].distance_m < p.radius_m[k] + skin_m_;
      }
    }
    if (error) std::rethrow_exception(error);

    list.clear();
    auto next_kept = kept.begin();
    for (std::uint32_t k = 0; k < n; ++k) {
      if (!wall_flag_[k]) continue;
      WallCandidate c{k, false, {}};
      while (next_kept != kept.end() && next_kept->first < k) ++next_kept;
      if (next_kept != kept.end() && next_kept->first == k) {
        c.touching = true;
        c.history = *next_kept->second;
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
  std::size_t bytes = heap_bytes(pairs_) + histories_.memory_bytes() +
                      heap_bytes(position_at_build_m_) + heap_bytes(id_at_build_) + heap_bytes(kept_start_) +
                      heap_bytes(kept_) + heap_bytes(wall_flag_) + grid_.memory_bytes();
  for (const auto& list : wall_candidates_) bytes += heap_bytes(list);
  return bytes;
}

}  // namespace dem
