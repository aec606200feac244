#pragma once
// The report's picture: error against run time, one point per setting, the Pareto front
// joined by a line and the default setting ringed.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace s3d::cli {

struct PlotPoint {
  std::string label;
  double timeMs = 0;    // x: run time per frame (> 0)
  double quality = 0;   // y: higher is better (PSNR, dB)
  bool onFront = false;
  bool isDefault = false;
};

// CV_8UC3 RGB plot of `points`,
// width x height px: x logarithmic when the times span more than a factor 4, else linear; the
// front's points filled and joined in time order; the default ringed in red; every point
// labelled; points more than 4 below the best quality sit on the bottom edge as triangles
// with their value. Throws std::invalid_argument for no points or a non-finite or non-positive time.
cv::Mat errorTimePlot(const std::vector<PlotPoint>& points, const std::string& title,
                      const std::string& xLabel, const std::string& yLabel, int width = 1200,
                      int height = 760);

}  // namespace s3d::cli
