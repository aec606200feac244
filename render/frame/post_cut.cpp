#include "render/frame/post_cut.h"

namespace s3d {

const char* postCutName(PostCut c) {
  switch (c) {
    case PostCut::Hdr: return "hdr";
    case PostCut::AfterMotionBlur: return "after-motion-blur";
    case PostCut::AfterBloom: return "after-bloom";
    case PostCut::BeforeMlaa: return "before-mlaa";
    case PostCut::Display: return "display";
  }
  return "?";
}

std::vector<PostCut> allPostCuts() {
  return {PostCut::Hdr, PostCut::AfterMotionBlur, PostCut::AfterBloom, PostCut::BeforeMlaa, PostCut::Display};
}

std::optional<PostCut> parsePostCut(std::string_view name) {
  for (PostCut c : allPostCuts())
    if (name == postCutName(c)) return c;
  return std::nullopt;
}

}  // namespace s3d
