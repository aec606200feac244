#include "io/channel_names.h"

namespace s3d {

std::vector<std::string> defaultChannelNames(int n) {
  if (n == 1) return {"Y"};
  static const char* const kRgba[] = {"R", "G", "B", "A"};
  std::vector<std::string> names;
  for (int c = 0; c < n; ++c)
    names.push_back(c < 4 ? std::string(kRgba[c]) : std::string("C").append(std::to_string(c)));
  return names;
}

bool isAlphaChannel(const std::string& name) {
  if (name == "A" || name == "alpha") return true;
  return name.size() > 2 && name.compare(name.size() - 2, 2, ".A") == 0;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace s3d
