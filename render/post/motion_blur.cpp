#include "render/post/motion_blur.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace s3d {
namespace {

cv::Vec3f bilinear(const cv::Mat& img, float x, float y) {  // x, y in pixel-center coordinates
  x = std::clamp(x, 0.0f, float(img.cols - 1));
  y = std::clamp(y, 0.0f, float(img.rows - 1));
  const int x0 = int(x), y0 = int(y);
  const int x1 = std::min(x0 + 1, img.cols - 1), y1 = std::min(y0 + 1, img.rows - 1);
  const float tx = x - float(x0), ty = y - float(y0);
  const cv::Vec3f a = img.at<cv::Vec3f>(y0, x0), b = img.at<cv::Vec3f>(y0, x1);
  const cv::Vec3f c = img.at<cv::Vec3f>(y1, x0), d = img.at<cv::Vec3f>(y1, x1);
  return (1 - ty) * ((1 - tx) * a + tx * b) + ty * ((1 - tx) * c + tx * d);
}

}  // namespace

long long objectVelocity(cv::Mat& velocity, const GBuffer& g, const Camera& now, const Camera& prev,
                         const std::vector<ObjectMotion>& byObjectId) {
  velocity.create(g.depth.size(), CV_32FC2);
  velocity.setTo(cv::Scalar::all(0));
  const cv::Matx44d toClip = viewToClip(prev) * worldToView(prev);
  const double W = fullWidth(prev), H = prev.height;
  (void)now;  // pixel positions are the current camera's by construction
  std::vector<long long> movingRows(std::size_t(g.depth.rows), 0);
  tbb::parallel_for(0, g.depth.rows, [&](int y) {
    const int* id = g.objectId.ptr<int>(y);
    const cv::Vec3f* p = g.position.ptr<cv::Vec3f>(y);
    cv::Vec2f* v = velocity.ptr<cv::Vec2f>(y);
    for (int x = 0; x < g.depth.cols; ++x) {
      const std::size_t o = std::size_t(id[x]);
      if (id[x] <= 0 || o >= byObjectId.size() || !byObjectId[o].moving) continue;
      const cv::Vec4d q = byObjectId[o].nowToPrev * cv::Vec4d(p[x][0], p[x][1], p[x][2], 1);
      const cv::Vec4d c = toClip * q;
      if (!(c[3] > 1e-6)) continue;  // behind the previous camera: no meaningful motion
      const double px = (c[0] / c[3] + 1) * W / 2, py = (1 - c[1] / c[3]) * H / 2;
      const cv::Vec2f d(float(x + 0.5 - px), float(y + 0.5 - py));
      if (!std::isfinite(d[0]) || !std::isfinite(d[1])) continue;
      v[x] = d;
      ++movingRows[std::size_t(y)];
    }
  });
  long long moving = 0;
  for (long long n : movingRows) moving += n;
  return moving;
}

void motionBlur(cv::Mat& dst, const cv::Mat& src, const cv::Mat& velocity, const MotionBlurSettings& s) {
  CV_Assert(src.type() == CV_32FC3 && velocity.type() == CV_32FC2 && velocity.size() == src.size() && dst.data != src.data);
  dst.create(src.size(), CV_32FC3);
  const int n = std::max(2, s.samples);
  tbb::parallel_for(0, src.rows, [&](int y) {
    const cv::Vec2f* v = velocity.ptr<cv::Vec2f>(y);
    const cv::Vec3f* in = src.ptr<cv::Vec3f>(y);
    cv::Vec3f* out = dst.ptr<cv::Vec3f>(y);
    for (int x = 0; x < src.cols; ++x) {
      cv::Vec2f d = s.shutter * v[x];
      const float len = std::sqrt(d.dot(d));
      if (!(len > 1e-3f)) {
        out[x] = in[x];
        continue;
      }
      if (len > s.maxPx) d *= s.maxPx / len;
      cv::Vec3f sum(0, 0, 0);
      for (int k = 0; k < n; ++k) {
        const float t = float(k) / float(n - 1) - 0.5f;  // centred on the pixel: the shutter's middle
        sum += bilinear(src, float(x) + t * d[0], float(y) + t * d[1]);
      }
      out[x] = sum / float(n);
    }
  });
}

}  // namespace s3d
