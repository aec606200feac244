#include "render/shadow/shadow_mask.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace s3d {
namespace {

constexpr int kBlock = 4;
constexpr float kInf = std::numeric_limits<float>::infinity();

struct BlockGrid {
  int w, h;    // pixels
  int bw, bh;  // blocks
  cv::Rect rect(int b) const {
    const int x0 = (b % bw) * kBlock, y0 = (b / bw) * kBlock;
    return {x0, y0, std::min(kBlock, w - x0), std::min(kBlock, h - y0)};
  }
};

// The low-resolution sample of block b: the test at its center pixel, its cascade, and whether
// its depths cross a cascade boundary or spread widely.
void sampleBlock(ShadowMaskScratch& m, const GBuffer& g, const Cascades& c, const ShadowMaskSettings& s,
                 const BlockGrid& grid, int b) {
  const cv::Rect r = grid.rect(b);
  const int cx = std::min(r.x + kBlock / 2, grid.w - 1), cy = std::min(r.y + kBlock / 2, grid.h - 1);
  float zMin = kInf, zMax = -kInf;
  for (int y = r.y; y < r.y + r.height; ++y) {
    const float* z = g.depth.ptr<float>(y);
    for (int x = r.x; x < r.x + r.width; ++x) {
      zMin = std::min(zMin, z[x]);
      zMax = std::max(zMax, z[x]);
    }
  }
  m.blockValue[std::size_t(b)] = pixelShadowVisibility(g, c, cx, cy);
  m.blockCascade[std::size_t(b)] = cascadeIndex(c, g.depth.at<float>(cy, cx));
  const int cMin = cascadeIndex(c, zMin), cMax = cascadeIndex(c, zMax);
  m.blockSpread[std::size_t(b)] = cMin != cMax || (cMin >= 0 && zMax - zMin > s.depthSpread * zMin);
}

// One tap of the depth-aware blur: the weight of q for p, 0 for sky.
inline double blurWeight(const std::vector<float>& gauss, int k, float zp, float zq, float eps) {
  return std::isfinite(zq) ? gauss[std::size_t(k)] / (eps + std::abs(zp - zq)) : 0.0;
}

// The low-resolution pass: every block's sample.
void sampleBlocks(ShadowMaskScratch& m, const GBuffer& g, const Cascades& c, const ShadowMaskSettings& s,
                  const BlockGrid& grid) {
  const std::size_t blocks = std::size_t(grid.bw) * std::size_t(grid.bh);
  m.blockValue.resize(blocks);
  m.blockCascade.resize(blocks);
  m.blockSpread.resize(blocks);
  m.blockEdge.resize(blocks);
  tbb::parallel_for(0, grid.bh, [&](int by) {
    for (int bx = 0; bx < grid.bw; ++bx) sampleBlock(m, g, c, s, grid, by * grid.bw + bx);
  });
}

// Accepts or re-evaluates each block (the 3x3 test) and fills the mask and the per-pixel edge mask.
void fillBlocks(cv::Mat& mask, cv::Mat& edgePixels, ShadowMaskScratch& m, const GBuffer& g, const Cascades& c,
                const BlockGrid& grid) {
  mask.create(g.depth.size(), CV_32F);
  edgePixels.create(g.depth.size(), CV_8U);
  tbb::parallel_for(0, grid.bh, [&](int by) {
    for (int bx = 0; bx < grid.bw; ++bx) {
      const int b = by * grid.bw + bx;
      const float v = m.blockValue[std::size_t(b)];
      const int cascade = m.blockCascade[std::size_t(b)];
      bool accepted = (v == 0 || v == 1) && !m.blockSpread[std::size_t(b)];
      for (int ny = std::max(0, by - 1); accepted && ny <= std::min(grid.bh - 1, by + 1); ++ny)
        for (int nx = std::max(0, bx - 1); accepted && nx <= std::min(grid.bw - 1, bx + 1); ++nx) {
          const std::size_t n = std::size_t(ny * grid.bw + nx);
          accepted = m.blockValue[n] == v && m.blockCascade[n] == cascade;
        }
      m.blockEdge[std::size_t(b)] = !accepted;
      const cv::Rect r = grid.rect(b);
      for (int y = r.y; y < r.y + r.height; ++y) {
        float* out = mask.ptr<float>(y);
        std::uint8_t* e = edgePixels.ptr<std::uint8_t>(y);
        for (int x = r.x; x < r.x + r.width; ++x) {
          out[x] = accepted ? v : pixelShadowVisibility(g, c, x, y);
          e[x] = accepted ? 0 : 1;
        }
      }
    }
  });
}

// The edge blocks in order (m.edgeBlocks) and the counts.
ShadowMaskStats listEdgeBlocks(ShadowMaskScratch& m, const BlockGrid& grid) {
  const int blocks = grid.bw * grid.bh;
  ShadowMaskStats stats;
  stats.pixels = (long long)grid.w * grid.h;
  stats.blocks = blocks;
  m.edgeBlocks.clear();
  for (int b = 0; b < blocks; ++b)
    if (m.blockEdge[std::size_t(b)]) {
      m.edgeBlocks.push_back(b);
      stats.reevaluatedPixels += grid.rect(b).area();
    }
  stats.edgeBlocks = (long long)m.edgeBlocks.size();
  return stats;
}

// G(k) for k = -r..r (index k + r).
std::vector<float> gaussTaps(const ShadowMaskSettings& s) {
  const int r = s.blurRadiusPx;
  std::vector<float> gauss(std::size_t(2 * r + 1));
  for (int k = -r; k <= r; ++k) gauss[std::size_t(k + r)] = std::exp(-0.5f * float(k * k) / (s.blurSigmaPx * s.blurSigmaPx));
  return gauss;
}

// The blur runs on the edge blocks' pixels only. The first pass writes `horizontal` at edge
// pixels from the mask; the second writes the mask at edge pixels from `horizontal` where the
// tap is an edge pixel and from the (unchanged there) mask where it is not: no pixel is read
// after it is written, so the order of the blocks does not matter.
void blurEdgeRows(cv::Mat& horizontal, const cv::Mat& mask, const ShadowMaskScratch& m, const GBuffer& g,
                  const ShadowMaskSettings& s, const BlockGrid& grid, const std::vector<float>& gauss) {
  const int r = s.blurRadiusPx;
  tbb::parallel_for(0, int(m.edgeBlocks.size()), [&](int i) {
    const cv::Rect rc = grid.rect(m.edgeBlocks[std::size_t(i)]);
    for (int y = rc.y; y < rc.y + rc.height; ++y) {
      const float* z = g.depth.ptr<float>(y);
      const float* in = mask.ptr<float>(y);
      float* out = horizontal.ptr<float>(y);
      for (int x = rc.x; x < rc.x + rc.width; ++x) {
        if (!std::isfinite(z[x])) {
          out[x] = in[x];
          continue;
        }
        double sum = 0, wsum = 0;
        for (int k = std::max(-r, -x); k <= std::min(r, grid.w - 1 - x); ++k) {
          const double w = blurWeight(gauss, k + r, z[x], z[x + k], s.blurEpsM);
          sum += w * in[x + k];
          wsum += w;
        }
        out[x] = float(sum / wsum);  // the center tap alone gives wsum > 0
      }
    }
  });
}

void blurEdgeColumns(cv::Mat& mask, const cv::Mat& horizontal, const cv::Mat& edgePixels, const ShadowMaskScratch& m,
                     const GBuffer& g, const ShadowMaskSettings& s, const BlockGrid& grid, const std::vector<float>& gauss) {
  const int r = s.blurRadiusPx;
  tbb::parallel_for(0, int(m.edgeBlocks.size()), [&](int i) {
    const cv::Rect rc = grid.rect(m.edgeBlocks[std::size_t(i)]);
    for (int y = rc.y; y < rc.y + rc.height; ++y) {
      for (int x = rc.x; x < rc.x + rc.width; ++x) {
        const float zp = g.depth.at<float>(y, x);
        if (!std::isfinite(zp)) continue;
        double sum = 0, wsum = 0;
        for (int k = std::max(-r, -y); k <= std::min(r, grid.h - 1 - y); ++k) {
          const int qy = y + k;
          const double w = blurWeight(gauss, k + r, zp, g.depth.at<float>(qy, x), s.blurEpsM);
          const float q = edgePixels.at<std::uint8_t>(qy, x) ? horizontal.at<float>(qy, x) : mask.at<float>(qy, x);
          sum += w * q;
          wsum += w;
        }
        mask.at<float>(y, x) = float(sum / wsum);
      }
    }
  });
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
  ShadowMaskScratch scratch;
  return deferredShadowMask(mask, edgePixels, scratch, g, c, s);
}

ShadowMaskStats deferredShadowMask(cv::Mat& mask, cv::Mat& edgePixels, ShadowMaskScratch& m, const GBuffer& g,
                                   const Cascades& c, const ShadowMaskSettings& s) {
  assert(!c.maps.empty());
  const BlockGrid grid{g.depth.cols, g.depth.rows, (g.depth.cols + kBlock - 1) / kBlock, (g.depth.rows + kBlock - 1) / kBlock};
  sampleBlocks(m, g, c, s, grid);
  fillBlocks(mask, edgePixels, m, g, c, grid);
  const ShadowMaskStats stats = listEdgeBlocks(m, grid);
  if (!s.blur || s.blurRadiusPx <= 0 || m.edgeBlocks.empty()) return stats;
  const std::vector<float> gauss = gaussTaps(s);
  m.horizontal.create(g.depth.size(), CV_32F);
  blurEdgeRows(m.horizontal, mask, m, g, s, grid, gauss);
  blurEdgeColumns(mask, m.horizontal, edgePixels, m, g, s, grid, gauss);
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
