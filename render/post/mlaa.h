#pragma once
// Morphological anti-aliasing (Reshetov, HPG 2009; docs/renderer.md section 6), on
// display-encoded RGB: edges where the gamma-space luma of a pixel and its top (left)
// neighbour differ by >= threshold; every run of such edges along a row (column), up to
// maxRun pixels, is classified by the crossing edges at its two ends as L (one end steps),
// Z (the ends step to opposite sides) or U (both to the same side), and reconstructed as a
// line: L from 0.5 at the stepping end to 0 at the other, Z from +0.5 to -0.5, U as two Ls
// meeting in the middle. A pixel that the line cuts takes the area a between the edge and
// the line from the pixel across the edge: c' = (1 - a) c + a c_across. Weights come from the
// input only and horizontal and vertical contributions add, so the result does not depend
// on the order of the runs or on the thread count.

#include <opencv2/core.hpp>

namespace s3d {

struct MlaaSettings {
  float threshold = 0.1f;  // luma difference of an edge (SMAA medium/high)
  int maxRun = 32;         // longest edge run followed, pixels
};

// Working memory of mlaa, kept from frame to frame (fresh pages would cost more than the filter).
struct MlaaScratch {
  cv::Mat luma, top, left, up, down, lw, rw, leftT, topT, lwT, rwT;
};

// Anti-aliases `rgb` (CV_32FC3, display-encoded values in [0, 1]) into `out` (allocated;
// must not alias rgb). Returns the number of pixels changed.
long long mlaa(cv::Mat& out, const cv::Mat& rgb, const MlaaSettings& s = {});
long long mlaa(cv::Mat& out, const cv::Mat& rgb, MlaaScratch& scratch, const MlaaSettings& s = {});

}  // namespace s3d
