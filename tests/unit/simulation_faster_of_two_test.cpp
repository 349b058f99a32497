// The chooser of the faster of two options (dem/simulation/faster_of_two.h), fed made-up run
// times: it runs a trial of each option in turn, keeps the one whose median run was shorter for
// the exploit runs, swaps the trial's order each time, and counts the runs of each.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <vector>

#include "dem/simulation/faster_of_two.h"

using namespace dem;

namespace {
/// Feeds `runs` runs, each taking seconds_of[option()], and returns the options used in turn.
std::vector<int> feed(FasterOfTwo& chooser, int runs, const double (&seconds_of)[2]) {
  std::vector<int> used;
  for (int k = 0; k < runs; ++k) {
    used.push_back(chooser.option());
    chooser.record(seconds_of[chooser.option()]);
  }
  return used;
}
}  // namespace

TEST_CASE("Faster of two: a trial of each, then the faster one, then a trial in the other order", "[simulation][threads]") {
  FasterOfTwo chooser(3, 4);
  // Option 1 is faster: trial 0 0 0 | 1 1 1, then 1 for 4 runs, then the next trial, which starts
  // with 1 (two of its three runs here).
  CHECK(feed(chooser, 12, {2.0, 1.0}) == std::vector<int>{0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1});
  CHECK(chooser.chosen() == 1);
  // Now option 0 is faster: the trial's last run with 1, its arm of 0 0 0, then 0 for the 4
  // exploit runs, then the next trial, which starts with 0.
  CHECK(feed(chooser, 9, {1.0, 2.0}) == std::vector<int>{1, 0, 0, 0, 0, 0, 0, 0, 0});
  CHECK(chooser.chosen() == 0);
  CHECK(chooser.runs_with(0) == 11);
  CHECK(chooser.runs_with(1) == 10);
}

TEST_CASE("Faster of two: the median ignores an odd long run, and a tie keeps option 0", "[simulation][threads]") {
  FasterOfTwo chooser(5, 10);
  // Option 1's runs take 1 s but one of them 100 s (an interrupt): its median, 1 s, still wins
  // against option 0's 2 s, though its sum does not.
  for (double s : {2.0, 2.0, 2.0, 2.0, 2.0, 1.0, 100.0, 1.0, 1.0, 1.0}) chooser.record(s);
  CHECK(chooser.chosen() == 1);
  CHECK(chooser.option() == 1);
  FasterOfTwo tied(2, 10);
  for (int k = 0; k < 4; ++k) tied.record(1.0);
  CHECK(tied.chosen() == 0);
  CHECK(tied.option() == 0);
}

TEST_CASE("Faster of two: with no exploit runs the trials follow each other", "[simulation][threads]") {
  FasterOfTwo chooser(2, 0);
  CHECK(feed(chooser, 8, {2.0, 1.0}) == std::vector<int>{0, 0, 1, 1, 1, 1, 0, 0});
  CHECK(chooser.chosen() == 1);
  CHECK_THROWS_AS(FasterOfTwo(0, 10), std::invalid_argument);
}
