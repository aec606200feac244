#include "render/shadow/view_shadowing.h"

#include <tbb/parallel_for.h>

#include <cassert>
#include <chrono>

namespace s3d {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

}  // namespace

void viewShadowMask(ViewShadowing& out, const GBuffer& g, const FrameShadowing& f) {
  assert(f.cascades);
  out.stats = {};
  const auto t = Clock::now();
  if (f.fullResolutionMask) {
    fullResolutionShadowMask(out.mask, g, *f.cascades);
    out.edgePixels.create(g.depth.size(), CV_8U);
    out.edgePixels.setTo(1);
    out.stats.pixels = out.stats.reevaluatedPixels = (long long)g.depth.total();
  } else {
    out.stats = deferredShadowMask(out.mask, out.edgePixels, out.maskScratch, g, *f.cascades, f.mask);
  }
  out.maskMs = msSince(t);
}

void viewSunVisibility(ViewShadowing& out, const GBuffer& g, const FrameShadowing& f) {
  out.staticMs = 0;
  if (!f.cascades) {  // no mask this frame
    out.stats = {};
    out.maskMs = 0;
  }
  const bool haveStatic = f.proxyMap || f.lightmap;
  if (!f.cascades && !haveStatic) {
    out.sunVisibility.release();
    out.bounce.release();
    return;
  }
  if (!haveStatic) {
    out.sunVisibility = out.mask;  // shares the plane: the mask is the visibility
    out.bounce.release();
    return;
  }
  const auto t = Clock::now();
  if (out.sunVisibility.data == out.mask.data) out.sunVisibility.release();  // was shared with the mask
  out.sunVisibility.create(g.depth.size(), CV_32F);
  if (f.lightmap) {
    out.bounce.create(g.depth.size(), CV_32FC3);
  } else {
    out.bounce.release();
  }
  const int rows = g.depth.rows, band = 8;
  tbb::parallel_for(0, (rows + band - 1) / band, [&](int b) {
    for (int y = b * band; y < std::min(rows, (b + 1) * band); ++y) {
      const int* id = g.objectId.ptr<int>(y);
      const cv::Vec3f* n = g.normal.ptr<cv::Vec3f>(y);
      const cv::Vec3f* p = g.position.ptr<cv::Vec3f>(y);
      const cv::Vec2f* uv = g.uv.ptr<cv::Vec2f>(y);
      const float* m = f.cascades ? out.mask.ptr<float>(y) : nullptr;
      float* vis = out.sunVisibility.ptr<float>(y);
      cv::Vec3f* bounce = f.lightmap ? out.bounce.ptr<cv::Vec3f>(y) : nullptr;
      for (int x = 0; x < g.depth.cols; ++x) {
        float v = m ? m[x] : 1.0f;
        cv::Vec3f e(0, 0, 0);
        if (id[x] != 0) {
          const bool dynamic = std::size_t(id[x]) < f.dynamicById.size() && f.dynamicById[std::size_t(id[x])];
          bool done = false;
          if (!dynamic && f.lightmap) {
            const LightmapSample s = sampleLightmap(*f.lightmap, id[x], n[x], uv[x]);
            if (s.found) {
              v *= s.sunVisibility;
              e = s.bounce;
              done = true;
            }
          }
          if (!done && f.proxyMap) v *= shadowVisibility(*f.proxyMap, p[x], n[x], f.proxyBias);
        }
        vis[x] = v;
        if (bounce) bounce[x] = e;
      }
    }
  });
  out.staticMs = msSince(t);
}

}  // namespace s3d
