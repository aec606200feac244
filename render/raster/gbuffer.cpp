#include "render/raster/gbuffer.h"

#include <stdexcept>

namespace s3d {

void allocateGBuffer(GBuffer& g, const Camera& cam) {
  if (cam.width < 1 || cam.height < 1 || cam.overscanPx < 0)
    throw std::invalid_argument("G-buffer: camera size must be positive and overscan non-negative");
  const cv::Size size(fullWidth(cam), cam.height);
  g.depth.create(size, CV_32F);
  g.normal.create(size, CV_32FC3);
  g.position.create(size, CV_32FC3);
  g.uv.create(size, CV_32FC2);
  g.objectId.create(size, CV_32S);
  g.materialId.create(size, CV_32S);
  g.triangle.create(size, CV_32S);
}

}  // namespace s3d
