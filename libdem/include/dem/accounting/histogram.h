#pragma once
// A histogram over caller-given bin edges that also sums a value per bin, so the same object
// gives a distribution (counts) and a binned mean (sum / count), e.g. the mean normal force of
// the blade contacts at each distance from the axis.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dem {

/// Throws InputError naming `name` unless `edges` are at least two, finite and strictly increasing.
void validate_edges(const std::string& name, const std::vector<double>& edges);

/// Bin of x among ascending `edges`: [edges[b], edges[b+1]), the last bin closed; nothing
/// outside them (or for NaN).
std::optional<std::size_t> bin_index(const std::vector<double>& edges, double x);

/// n + 1 edges of n equal bins on [lower, upper].
std::vector<double> linear_edges(double lower, double upper, std::size_t bins);
/// n + 1 edges of n bins equal in log on [lower, upper], lower > 0 (forces spread over decades).
std::vector<double> log_edges(double lower, double upper, std::size_t bins);

/// A histogram's bin counts kept apart from it, by one thread say, then added to it
/// (Histogram::add(const HistogramTally&)): integers, so the order of the additions does not
/// matter. Sized by Histogram::empty_tally().
struct HistogramTally {
  std::vector<std::uint64_t> counts;
  std::uint64_t underflow = 0, overflow = 0;
  void clear();
};

class Histogram {
 public:
  /// Throws InputError naming `name` on bad edges (validate_edges).
  Histogram(std::string name, std::vector<double> edges);

  /// Counts x in its bin_index() and adds `value` to that bin's sum; x below the edges (or NaN)
  /// counts as underflow, above them as overflow.
  void add(double x, double value = 0.0);
  /// Counts x in `tally` (of empty_tally()) as add(x) counts it here, with no value; returns
  /// its bin, or bins() outside the edges.
  std::size_t count(double x, HistogramTally& tally) const;
  /// Adds a tally's counts; the sums stay as they are (a tally carries no values). Throws
  /// InputError on a tally of another number of bins.
  void add(const HistogramTally& tally);
  HistogramTally empty_tally() const { return {std::vector<std::uint64_t>(bins(), 0)}; }
  void clear();

  const std::string& name() const { return name_; }
  const std::vector<double>& edges() const { return edges_; }
  std::size_t bins() const { return sums_.size(); }
  const std::vector<std::uint64_t>& counts() const { return tally_.counts; }
  const std::vector<double>& sums() const { return sums_; }
  /// sums()[b] / counts()[b], 0 for an empty bin.
  double mean(std::size_t bin) const;
  std::uint64_t underflow() const { return tally_.underflow; }
  std::uint64_t overflow() const { return tally_.overflow; }
  /// Entries inside the edges.
  std::uint64_t total() const;

 private:
  /// bin_index(edges_, x) of an x within the edges, from a first guess when they are about
  /// evenly spaced in x or in log x (the contact statistics' edges), corrected against them:
  /// the same bin, in O(1).
  std::size_t bin_inside(double x) const;

  std::string name_;
  std::vector<double> edges_;
  enum class Spacing { uneven, linear, logarithmic } spacing_ = Spacing::uneven;
  double bins_per_unit_ = 0.0;  ///< per unit of x - edges.front(), or of log2(x / edges.front())
  double log2_lower_ = 0.0;     ///< log2(edges.front()) of logarithmic edges
  HistogramTally tally_;
  std::vector<double> sums_;
};

}  // namespace dem
