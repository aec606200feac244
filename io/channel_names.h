#pragma once
// Channel naming conventions shared by the image and stereo EXR code. Internal to io/.

#include <string>
#include <vector>

namespace s3d {

// Names for n unnamed channels: "Y" for one, else R, G, B, A, then "C4", "C5", ...
std::vector<std::string> defaultChannelNames(int n);

// True for alpha: "A", "alpha", or a layer's alpha such as "diffuse.A". Alpha is coverage,
// not light, so transfer conversions leave it alone.
bool isAlphaChannel(const std::string& name);

// "R, G, B, A" for messages.
std::string joinNames(const std::vector<std::string>& names);

}  // namespace s3d
