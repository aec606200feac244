// The object-id AOV is an integer: every id that `s3d render` writes (center and true eyes)
// and every id of the eyes `s3d convert` makes from a rendered center is the id of an object
// of the scene (or 0, the sky), never a blend of two, also at the edges between objects.
#include <fstream>
#include <set>

#include "cli_test_support.h"
#include "diffuse_clip.h"

namespace s3d::test {
namespace {

constexpr int kObjects = 5;  // kDiffuseClip's instances: ids 1..5, 0 the sky

cv::Mat idPlane(const fs::path& exr) {
  const Image img = readImage(exr.string(), 0);
  const auto it = std::find(img.channels.begin(), img.channels.end(), "id");
  EXPECT_NE(it, img.channels.end()) << exr;
  cv::Mat plane;
  cv::extractChannel(img.pixels, plane, it == img.channels.end() ? 0 : int(it - img.channels.begin()));
  return plane;
}

// Every value is a whole id in [0, kObjects]; returns how many pixels lie at an edge between
// two different objects (left or top neighbour with another nonzero id), so that a caller can
// tell the image had edges where a blend could show.
int checkIds(const cv::Mat& id, const std::string& what) {
  int edges = 0, bad = 0;
  for (int y = 0; y < id.rows; ++y)
    for (int x = 0; x < id.cols; ++x) {
      const float v = id.at<float>(y, x);
      const bool whole = v >= 0 && v <= kObjects && v == std::floor(v);
      if (!whole && bad++ < 5) ADD_FAILURE() << what << ": id " << v << " at (" << x << ", " << y << ")";
      for (auto [dx, dy] : {std::pair{-1, 0}, {0, -1}}) {
        if (x + dx < 0 || y + dy < 0) continue;
        const float n = id.at<float>(y + dy, x + dx);
        edges += v != 0 && n != 0 && n != v;
      }
    }
  EXPECT_EQ(bad, 0) << what;
  return edges;
}

class RenderIds : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    fs::create_directories(dir_);
    std::ofstream(dir_ / "clip.json") << kDiffuseClip;
    const RunResult r = runS3d("render " + q(dir_ / "clip.json") + " -o " + q(dir_ / "out") +
                               " --width 160 --height 90 --overscan 8 --truth --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
};

TEST_F(RenderIds, RenderedCenterAndTrueEyesHoldWholeObjectIdsAtEdges) {
  for (const char* view : {"center", "left", "right"})
    EXPECT_GT(checkIds(idPlane(dir_ / "out" / (std::string(view) + ".0000.exr")), view), 20) << view;
}

TEST_F(RenderIds, ConvertedEyesHoldWholeObjectIdsAtEdges) {
  for (const char* filter : {"linear", "cubic"}) {
    const fs::path out = dir_ / filter;
    const RunResult c = runS3d("convert --color " + q(dir_ / "out" / "center.0000.exr") + " --filter " + filter +
                               " -o " + q(out / "%V.exr"));
    ASSERT_EQ(c.exitCode, 0) << c.err;
    for (const char* eye : {"left", "right"})
      EXPECT_GT(checkIds(idPlane(out / (std::string(eye) + ".exr")), std::string(filter) + " " + eye), 20);
  }
}

}  // namespace
}  // namespace s3d::test
