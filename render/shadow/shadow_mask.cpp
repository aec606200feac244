#include "render/shadow/shadow_mask.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <cassert>
#include <cmath>
#include <vector>

namespace s3d {
namespace {

constexpr int kBlock = 4;

struct BlockSample {
  float value;
  int cascade;
  bool spread;  // depths of the block cross a cascade boundary or spread widely
};

BlockSample sampleBlock(const GBuffer& g, const Cascades& c, const ShadowMaskSettings& s, int bx, int by) {
  const int w = g.depth.cols, h = g.depth.rows;
  const int x0 = bx * kBlock, y0 = by * kBlock, x1 = std::min(w, x0 + kBlock), y1 = std::min(h, y0 + kBlock);
  const int cx = std::min(x0 + kBlock / 2, w - 1), cy = std::min(y0 + kBlock / 2, h - 1);
  float zMin = std::numeric_limits<float>::infinity(), zMax = -zMin;
  for (int y = y0; y < y1; ++y) {
    const float* z = g.depth.ptr<float>(y);
    for (int x = x0; x < x1; ++x) {
      zMin = std::min(zMin, z[x]);
      zMax = std::max(zMax, z[x]);
    }
  }
  BlockSample b;
  b.value = pixelShadowVisibility(g, c, cx, cy);
  b.cascade = cascadeIndex(c, g.depth.at<float>(cy, cx));
  const int cMin = cascadeIndex(c, zMin), cMax = cascadeIndex(c, zMax);
  b.spread = cMin != cMax || (cMin >= 0 && zMax - zMin > s.depthSpread * zMin);
  return b;
}

// One pass of the depth-aware blur along (dx, dy) over the edge pixels of rows [y0, y1).
void blurPass(cv::Mat& dst, const cv::Mat& src, const cv::Mat& edge, const cv::Mat& depth, const ShadowMaskSettings& s,
              const std::vector<float>& gauss, int dx, int dy, int y0, int y1) {
  const int w = src.cols, h = src.rows, r = s.blurRadiusPx;
  for (int y = y0; y < y1; ++y) {
    const std::uint8_t* e = edge.ptr<std::uint8_t>(y);
    const float* zp = depth.ptr<float>(y);
    const float* in = src.ptr<float>(y);
    float* out = dst.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      if (!e[x] || !std::isfinite(zp[x])) {
        out[x] = in[x];
        continue;
      }
      double sum = 0, wsum = 0;
      for (int k = -r; k <= r; ++k) {
        const int qx = x + k * dx, qy = y + k * dy;
        if (qx < 0 || qy < 0 || qx >= w || qy >= h) continue;
        const float zq = depth.at<float>(qy, qx);
        if (!std::isfinite(zq)) continue;  // sky takes no part in a surface's blur
        const double wq = gauss[std::size_t(k + r)] / (s.blurEpsM + std::abs(zp[x] - zq));
        sum += wq * src.at<float>(qy, qx);
        wsum += wq;
      }
      out[x] = float(sum / wsum);  // the center tap alone gives wsum > 0
    }
  }
}

template <class F>
void parallelRows(int rows, int band, F&& f) {
  const int bands = (rows + band - 1) / band;
  tbb::parallel_for(0, bands, [&](int b) { f(b * band, std::min(rows, (b + 1) * band)); });
}

}  // namespace

float pixelShadowVisibility(const GBuffer& g, const Cascades& c, int x, int y) {
  if (g.objectId.at<int>(y, x) == 0) return 1;
  const cv::Vec3f& n = g.normal.at<cv::Vec3f>(y, x);
  const cv::Vec3d& l = c.maps.front().basis.toSun;
  if (n[0] * l[0] + n[1] * l[1] + n[2] * l[2] <= 0) return 0;  // facing away: the sun cannot reach it
  return cascadeVisibility(c, g.position.at<cv::Vec3f>(y, x), n, g.depth.at<float>(y, x));
}

ShadowMaskStats deferredShadowMask(cv::Mat& mask, cv::Mat& edgePixels, const GBuffer& g, const Cascades& c,
                                   const ShadowMaskSettings& s) {
  assert(!c.maps.empty());
  const int w = g.depth.cols, h = g.depth.rows;
  const int bw = (w + kBlock - 1) / kBlock, bh = (h + kBlock - 1) / kBlock;
  std::vector<BlockSample> blocks(std::size_t(bw) * bh);
  tbb::parallel_for(0, bh, [&](int by) {
    for (int bx = 0; bx < bw; ++bx) blocks[std::size_t(by) * bw + bx] = sampleBlock(g, c, s, bx, by);
  });

  mask.create(h, w, CV_32F);
  edgePixels.create(h, w, CV_8U);
  std::vector<std::uint8_t> isEdge(blocks.size());
  tbb::parallel_for(0, bh, [&](int by) {
    for (int bx = 0; bx < bw; ++bx) {
      const BlockSample& b = blocks[std::size_t(by) * bw + bx];
      bool accepted = (b.value == 0 || b.value == 1) && !b.spread;
      for (int ny = std::max(0, by - 1); accepted && ny <= std::min(bh - 1, by + 1); ++ny)
        for (int nx = std::max(0, bx - 1); accepted && nx <= std::min(bw - 1, bx + 1); ++nx) {
          const BlockSample& n = blocks[std::size_t(ny) * bw + nx];
          accepted = n.value == b.value && n.cascade == b.cascade;
        }
      isEdge[std::size_t(by) * bw + bx] = !accepted;
      const int x0 = bx * kBlock, y0 = by * kBlock, x1 = std::min(w, x0 + kBlock), y1 = std::min(h, y0 + kBlock);
      for (int y = y0; y < y1; ++y) {
        float* m = mask.ptr<float>(y);
        std::uint8_t* e = edgePixels.ptr<std::uint8_t>(y);
        for (int x = x0; x < x1; ++x) {
          m[x] = accepted ? b.value : pixelShadowVisibility(g, c, x, y);
          e[x] = accepted ? 0 : 1;
        }
      }
    }
  });

  ShadowMaskStats stats;
  stats.pixels = (long long)w * h;
  stats.blocks = (long long)blocks.size();
  for (int by = 0; by < bh; ++by)
    for (int bx = 0; bx < bw; ++bx)
      if (isEdge[std::size_t(by) * bw + bx]) {
        ++stats.edgeBlocks;
        stats.reevaluatedPixels += (long long)(std::min(w, bx * kBlock + kBlock) - bx * kBlock) *
                                   (std::min(h, by * kBlock + kBlock) - by * kBlock);
      }

  if (s.blur && s.blurRadiusPx > 0 && stats.edgeBlocks > 0) {
    std::vector<float> gauss(std::size_t(2 * s.blurRadiusPx + 1));
    for (int k = -s.blurRadiusPx; k <= s.blurRadiusPx; ++k)
      gauss[std::size_t(k + s.blurRadiusPx)] = std::exp(-0.5f * float(k * k) / (s.blurSigmaPx * s.blurSigmaPx));
    cv::Mat tmp(h, w, CV_32F);
    parallelRows(h, 16, [&](int y0, int y1) { blurPass(tmp, mask, edgePixels, g.depth, s, gauss, 1, 0, y0, y1); });
    parallelRows(h, 16, [&](int y0, int y1) { blurPass(mask, tmp, edgePixels, g.depth, s, gauss, 0, 1, y0, y1); });
  }
  return stats;
}

void fullResolutionShadowMask(cv::Mat& mask, const GBuffer& g, const Cascades& c) {
  mask.create(g.depth.size(), CV_32F);
  parallelRows(mask.rows, 8, [&](int y0, int y1) {
    for (int y = y0; y < y1; ++y) {
      float* m = mask.ptr<float>(y);
      for (int x = 0; x < mask.cols; ++x) m[x] = pixelShadowVisibility(g, c, x, y);
    }
  });
}

ShadowMaskError compareShadowMasks(const cv::Mat& a, const cv::Mat& b, float threshold) {
  assert(a.size() == b.size() && a.type() == CV_32F && b.type() == CV_32F);
  ShadowMaskError e;
  long long differing = 0;
  double sum = 0;
  for (int y = 0; y < a.rows; ++y) {
    const float* pa = a.ptr<float>(y);
    const float* pb = b.ptr<float>(y);
    for (int x = 0; x < a.cols; ++x) {
      const double d = std::abs(double(pa[x]) - pb[x]);
      sum += d;
      e.maxAbs = std::max(e.maxAbs, d);
      differing += d > threshold;
    }
  }
  const double n = double(a.total());
  e.meanAbs = n ? sum / n : 0;
  e.differingShare = n ? differing / n : 0;
  return e;
}

}  // namespace s3d
