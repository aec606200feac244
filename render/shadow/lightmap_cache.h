#pragma once
// The lightmap's disk cache: DIR/lightmap-<key as 16 hex digits>.bin, a little-endian binary
// dump of the charts after a magic and the key. A file whose key or layout does not match is
// ignored and rebaked; the new file is written under a temporary name and renamed.

#include <filesystem>

#include "render/shadow/lightmap.h"

namespace s3d {

std::filesystem::path lightmapCachePath(const std::filesystem::path& dir, std::uint64_t key);

// The cached lightmap of this scene if DIR holds one, else a fresh bake that is then written
// there (DIR is created). `fromCache` says which. Throws std::runtime_error naming the file
// when DIR cannot be created or the file cannot be written.
Lightmap loadOrBakeLightmap(const std::filesystem::path& dir, const Scene& scene, const SceneMeshes& meshes,
                            const LightmapSettings& s, bool& fromCache);

// Reads a cache file; false if missing or not a valid file for `key`.
bool readLightmap(Lightmap& out, const std::filesystem::path& file, std::uint64_t key);
// Writes atomically; throws std::runtime_error naming the file on failure.
void writeLightmap(const Lightmap& lm, const std::filesystem::path& file);

}  // namespace s3d
