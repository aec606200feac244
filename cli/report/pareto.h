#pragma once
// The Pareto front of error against run time.

#include <span>
#include <vector>

namespace s3d::cli {

// Differences that count as ties: measured times within a share of each other (run-to-run
// noise) and qualities within an absolute amount (PSNR, dB).
struct ParetoTies {
  double timeShare = 0;  // e.g. 0.05: times within 5% tie
  double quality = 0;    // e.g. 0.05 dB
};

// Per point: whether it lies on the front. Point i is off it when another point j is at least
// as fast and at least as good, up to the ties (timeMs_j <= timeMs_i (1 + timeShare), quality_j
// >= quality_i - quality; higher quality is better), and better beyond a tie in one of the two
// (timeMs_j < timeMs_i (1 - timeShare) or quality_j > quality_i + quality). With no ties this is
// plain dominance; equal points are all on the front. Throws std::invalid_argument for spans
// of different lengths or negative ties.
std::vector<bool> paretoFront(std::span<const double> timeMs, std::span<const double> quality, ParetoTies ties = {});

}  // namespace s3d::cli
