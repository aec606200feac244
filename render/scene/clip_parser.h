#pragma once
// Clip files (clips/*.json) to the scene model (render/scene/scene.h). The format is
// documented key by key at the top of clip_parser.cpp; clips/track.json is the worked example. Every key is either modelled or an error, so a typo
// never silently falls back to a default.

#include "render/scene/clip_json.h"
#include "render/scene/scene.h"

#include <filesystem>
#include <string>
#include <string_view>

namespace s3d {

// Reads and parses the clip at `path`. Throws ClipError ("<file>: <key path>: <problem>") for a
// file that cannot be read or any problem parseClip reports.
Scene loadClip(const std::filesystem::path& path);

// Parses clip JSON text; `fileName` only names the file in messages and in Scene::fileName.
// Validates types, ranges (sizes > 0, colours in range, fov in (0, 180), ...), unique names and
// references (materials, splines, the chase target), and that an animation on an open spline
// stays on it for the whole frame range. Throws ClipError on the first problem.
Scene parseClip(std::string_view json, const std::string& fileName);

// A transform's `rotate` object ({ yaw?, pitch?, roll? } | { axis, angle }) into t; also used by
// the probe volumes' boxes (render/probe/probe_clip.cpp).
void parseRotate(const clipjson::JsonNode& rotate, Transform& t);

}  // namespace s3d
