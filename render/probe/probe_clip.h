#pragma once
// The clip's `probes` key (format at the top of probe_clip.cpp) into ProbeScene, with errors
// naming the file, the key path and the problem like the rest of the clip parser.

#include "render/probe/probe_desc.h"
#include "render/scene/clip_json.h"

namespace s3d {

// Throws ClipError on the first problem.
ProbeScene parseProbeScene(const clipjson::JsonNode& probes);

}  // namespace s3d
