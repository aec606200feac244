#pragma once
// Cuts of the post chain: the points between its passes where a frame can hand its image over
// to a stage the renderer does not know (the stereo conversion, which lives above render/) and
// where the chain can go on, on that stage's images (each synthesized eye), with the frame's
// exposure and settings. docs/renderer.md section 8 lists what each cut costs and gets wrong.
//
//   hdr -> motion blur -> after-motion-blur -> bloom -> after-bloom -> tone map, grade
//       -> before-mlaa -> MLAA -> display

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "render/post/post_chain.h"

namespace s3d {

enum class PostCut {
  Hdr,              // before motion blur: the HDR buffer (s * radiance) with its velocity
  AfterMotionBlur,  // before bloom: the HDR buffer, motion-blurred
  AfterBloom,       // before the tone map: HDR times the exposure, bloom added
  BeforeMlaa,       // display-encoded (sRGB in [0, 1]), tone-mapped and graded
  Display,          // the finished display image (float, before its 8 bits)
};

// "hdr", "after-motion-blur", "after-bloom", "before-mlaa", "display".
const char* postCutName(PostCut c);
std::optional<PostCut> parsePostCut(std::string_view name);
std::vector<PostCut> allPostCuts();

// The image at a cut. pixels: CV_32FC3 as the cut's comment says; velocity: CV_32FC2 (pixels per
// frame) at PostCut::Hdr when the frame's motion blur runs, else empty.
struct PostImage {
  cv::Mat pixels;
  cv::Mat velocity;
  cv::Mat copy;  // the frame's own copy, where the chain goes on in place after the cut (after-bloom)
  double handOverMs = 0;  // the time the hand-over took (the copy at after-bloom, the velocity at hdr)
};

// One image's way through the post chain, kept from frame to frame: working memory, result and
// the velocity its motion blur used.
struct ViewPost {
  PostScratch scratch;
  PostResult result;  // result.display: the 8-bit display image
  cv::Mat velocity;
};

}  // namespace s3d
