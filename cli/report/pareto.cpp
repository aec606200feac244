#include "cli/report/pareto.h"

#include <stdexcept>

namespace s3d::cli {

std::vector<bool> paretoFront(std::span<const double> timeMs, std::span<const double> quality, ParetoTies ties) {
  if (timeMs.size() != quality.size()) throw std::invalid_argument("paretoFront: spans of different lengths");
  if (!(ties.timeShare >= 0) || !(ties.quality >= 0)) throw std::invalid_argument("paretoFront: negative ties");
  const size_t n = timeMs.size();
  std::vector<bool> front(n, true);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n && front[i]; ++j) {
      const bool noWorse =
          timeMs[j] <= timeMs[i] * (1 + ties.timeShare) && quality[j] >= quality[i] - ties.quality;
      const bool better =
          timeMs[j] < timeMs[i] * (1 - ties.timeShare) || quality[j] > quality[i] + ties.quality;
      if (j != i && noWorse && better) front[i] = false;
    }
  return front;
}

}  // namespace s3d::cli
