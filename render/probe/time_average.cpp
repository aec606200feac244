#include "render/probe/time_average.h"

#include <cassert>

namespace s3d {

void timeAverageObjects(std::span<Sh9> sh, std::span<const std::uint8_t> dynamic, double share, ProbeHistory& history) {
  assert(dynamic.size() == sh.size() && share >= 0 && share < 1);
  if (history.sh.size() != sh.size()) {  // a new clip or a changed draw list: start over
    history.sh.assign(sh.size(), Sh9{});
    history.has.assign(sh.size(), 0);
  }
  for (std::size_t i = 0; i < sh.size(); ++i) {
    if (dynamic[i] && history.has[i] && share > 0) {
      Sh9 blended = shScaled(sh[i], float(1 - share));
      shAccumulate(blended, history.sh[i], float(share));
      sh[i] = blended;
    }
    history.sh[i] = sh[i];
    history.has[i] = 1;
  }
}

}  // namespace s3d
