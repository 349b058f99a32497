#include "dem/accounting/histogram.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <sstream>
#include <string>

#include "dem/core/error.h"

namespace dem {

namespace {
void check_range(double lower, double upper, std::size_t bins, bool positive) {
  if (bins == 0 || !std::isfinite(lower) || !std::isfinite(upper) || !(upper > lower) || (positive && !(lower > 0.0))) {
    std::ostringstream os;
    os << "histogram range [" << lower << ", " << upper << "] with " << bins << " bins: needs bins >= 1 and "
       << (positive ? "0 < lower < upper" : "lower < upper");
    throw InputError(os.str());
  }
}
// log2(x) of a positive, normal x to within 0.008: the exponent's bits, and for the mantissa a
// parabola that meets log2 at both ends. Only a first guess of a bin (Histogram::bin_inside):
// std::log took about a quarter of the contact statistics' sample (docs/performance-history.md,
// "Seventeenth session").
double rough_log2(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  const double exponent = double(static_cast<int>(bits >> 52) - 1023);
  const double t = std::bit_cast<double>((bits & 0x000FFFFFFFFFFFFFull) | 0x3FF0000000000000ull) - 1.0;  // [0, 1)
  return exponent + t * (1.3465 - 0.3465 * t);
}
}  // namespace

std::optional<std::size_t> bin_index(const std::vector<double>& edges, double x) {
  if (!(x >= edges.front()) || x > edges.back()) return std::nullopt;
  const auto it = std::upper_bound(edges.begin(), edges.end(), x);
  return std::min<std::size_t>(static_cast<std::size_t>(it - edges.begin()) - 1, edges.size() - 2);
}

std::vector<double> linear_edges(double lower, double upper, std::size_t bins) {
  check_range(lower, upper, bins, false);
  std::vector<double> edges(bins + 1);
  for (std::size_t b = 0; b <= bins; ++b) edges[b] = lower + (upper - lower) * static_cast<double>(b) / bins;
  edges.back() = upper;
  return edges;
}

std::vector<double> log_edges(double lower, double upper, std::size_t bins) {
  check_range(lower, upper, bins, true);
  std::vector<double> edges(bins + 1);
  const double ratio = std::log(upper / lower);
  for (std::size_t b = 0; b <= bins; ++b) edges[b] = lower * std::exp(ratio * static_cast<double>(b) / bins);
  edges.front() = lower;
  edges.back() = upper;
  return edges;
}

void validate_edges(const std::string& name, const std::vector<double>& edges) {
  bool ok = edges.size() >= 2;
  for (std::size_t b = 0; ok && b < edges.size(); ++b)
    ok = std::isfinite(edges[b]) && (b == 0 || edges[b] > edges[b - 1]);
  if (ok) return;
  std::ostringstream os;
  os << name << ".edges = [";
  for (std::size_t b = 0; b < edges.size(); ++b) os << (b ? ", " : "") << edges[b];
  os << "]: need at least two finite, strictly increasing edges";
  throw InputError(os.str());
}

Histogram::Histogram(std::string name, std::vector<double> edges) : name_(std::move(name)), edges_(std::move(edges)) {
  validate_edges(name_, edges_);
  const std::size_t bins = edges_.size() - 1;
  tally_.counts.assign(bins, 0);
  sums_.assign(bins, 0.0);
  // Even spacing within 1% of a bin: the guess is then off by at most one bin.
  auto even = [&](auto&& coordinate) {
    const double first = coordinate(edges_.front()), width = (coordinate(edges_.back()) - first) / double(bins);
    for (std::size_t b = 0; b <= bins; ++b)
      if (!(std::abs(coordinate(edges_[b]) - (first + width * double(b))) <= 0.01 * width)) return false;
    bins_per_unit_ = 1.0 / width;
    return true;
  };
  const double lower = edges_.front();
  if (even([](double e) { return e; }))
    spacing_ = Spacing::linear;
  else if (lower > 0.0 && even([lower](double e) { return std::log2(e / lower); })) {
    spacing_ = Spacing::logarithmic;
    log2_lower_ = std::log2(lower);
  }
}

std::size_t Histogram::bin_inside(double x) const {
  if (spacing_ == Spacing::uneven) return *bin_index(edges_, x);  // binary search
  const double guess = (spacing_ == Spacing::linear ? x - edges_.front() : rough_log2(x) - log2_lower_) * bins_per_unit_;
  const std::size_t last = edges_.size() - 2;
  std::size_t b = std::min(static_cast<std::size_t>(std::max(guess, 0.0)), last);
  while (b > 0 && x < edges_[b]) --b;
  while (b < last && x >= edges_[b + 1]) ++b;
  return b;
}

std::size_t Histogram::count(double x, HistogramTally& tally) const {
  // Binary search over the 71 edges of the contact statistics' histograms took 3% of the
  // driver's samples in a run without the energy ledger, and an optional bin returned through
  // memory stalled on every value outside the edges (docs/performance-history.md, "Fourteenth session").
  if (!(x >= edges_.front())) {
    ++tally.underflow;
    return bins();
  }
  if (x > edges_.back()) {
    ++tally.overflow;
    return bins();
  }
  const std::size_t bin = bin_inside(x);
  ++tally.counts[bin];
  return bin;
}

void Histogram::add(double x, double value) {
  if (const std::size_t bin = count(x, tally_); bin < bins()) sums_[bin] += value;
}

void Histogram::add(const HistogramTally& tally) {
  if (tally.counts.size() != bins())
    throw InputError(name_ + ": a tally of " + std::to_string(tally.counts.size()) + " bins added to " +
                     std::to_string(bins()) + " (make it with empty_tally())");
  for (std::size_t b = 0; b < bins(); ++b) tally_.counts[b] += tally.counts[b];
  tally_.underflow += tally.underflow;
  tally_.overflow += tally.overflow;
}

void HistogramTally::clear() {
  std::fill(counts.begin(), counts.end(), 0);
  underflow = overflow = 0;
}

void Histogram::clear() {
  tally_.clear();
  std::fill(sums_.begin(), sums_.end(), 0.0);
}

double Histogram::mean(std::size_t bin) const { return tally_.counts[bin] ? sums_[bin] / tally_.counts[bin] : 0.0; }

std::uint64_t Histogram::total() const { return std::accumulate(tally_.counts.begin(), tally_.counts.end(), std::uint64_t{0}); }

}  // namespace dem
