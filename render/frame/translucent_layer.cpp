#include "render/frame/translucent_layer.h"

#include <limits>

#include <tbb/parallel_for.h>

#include "render/shade/shade.h"

namespace s3d {

bool anyTranslucent(std::span<const DrawItem> items) {
  for (const DrawItem& it : items)
    if (it.translucent) return true;
  return false;
}

std::vector<DrawItem> opaqueItems(std::span<const DrawItem> items) {
  std::vector<DrawItem> out;
  out.reserve(items.size());
  for (const DrawItem& it : items)
    if (!it.translucent) out.push_back(it);
  return out;
}

void drawTranslucent(TranslucentLayer& out, cv::Mat& radiance, const cv::Mat& opaqueDepth, const Scene& scene,
                     std::span<const DrawItem> items, const Camera& cam, const RasterSettings& raster) {
  std::vector<DrawItem> translucent;
  for (const DrawItem& it : items)
    if (it.translucent) translucent.push_back(it);
  out.any = !translucent.empty();
  if (!out.any) return;
  rasterize(out.gbuffer, out.scratch, cam, translucent, raster);
  shadeFrame(out.radiance, out.gbuffer, cam, scene);  // unshadowed sun and the sky model
  out.rgba.create(radiance.size(), CV_32FC4);
  out.depth.create(radiance.size(), CV_32F);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  tbb::parallel_for(0, radiance.rows, [&](int y) {
    const float* zt = out.gbuffer.depth.ptr<float>(y);
    const float* zo = opaqueDepth.ptr<float>(y);
    const int* material = out.gbuffer.materialId.ptr<int>(y);
    const cv::Vec3f* t = out.radiance.ptr<cv::Vec3f>(y);
    cv::Vec3f* c = radiance.ptr<cv::Vec3f>(y);
    cv::Vec4f* layer = out.rgba.ptr<cv::Vec4f>(y);
    float* depth = out.depth.ptr<float>(y);
    for (int x = 0; x < radiance.cols; ++x) {
      if (!(zt[x] < zo[x])) {  // no translucent surface, or one behind the opaque (sky: +inf)
        layer[x] = cv::Vec4f(0, 0, 0, 0);
        depth[x] = kInf;
        continue;
      }
      const float a = scene.materials[std::size_t(material[x])].opacity;
      const cv::Vec3f premultiplied = a * t[x];
      layer[x] = cv::Vec4f(premultiplied[0], premultiplied[1], premultiplied[2], a);
      depth[x] = zt[x];
      c[x] = premultiplied + (1 - a) * c[x];
    }
  });
}

}  // namespace s3d
