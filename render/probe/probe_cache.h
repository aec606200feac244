#pragma once
// The disk cache of baked probe fields, keyed by the scene content the bake reads (the static
// geometry as drawn, materials, sun, sky, far plane and the probes' description), so a second
// render of a clip loads its probes instead of capturing them again, and any change that would
// change them captures anew. One file per key, written atomically (temporary name, rename).

#include <cstdint>
#include <filesystem>
#include <span>

#include "render/probe/probe_bake.h"

namespace s3d {

// FNV-1a (64 bit) over every input of bakeProbeField.
std::uint64_t probeBakeKey(const Scene& scene, std::span<const DrawItem> staticItems);

// $XDG_CACHE_HOME/s3d/probes, else $HOME/.cache/s3d/probes, else .s3d-cache/probes.
std::filesystem::path defaultProbeCacheDir();

// The file of `key` in `dir`.
std::filesystem::path probeCacheFile(const std::filesystem::path& dir, std::uint64_t key);

// Reads a cached field for scene (volumes taken from scene.probes). False if the file is missing
// or does not hold this key and these volumes' sizes (a stale or foreign file is not an error:
// the caller bakes again and overwrites it).
bool readProbeCache(ProbeField& out, const std::filesystem::path& file, std::uint64_t key, const Scene& scene);

// Throws std::runtime_error naming the file when it cannot be written.
void writeProbeCache(const std::filesystem::path& file, std::uint64_t key, const ProbeField& field);

// From the cache in `dir` if it holds this scene's field, else baked and stored there (an empty
// dir: no cache). stats->fromCache tells which.
ProbeField loadOrBakeProbeField(const Scene& scene, const SceneMeshes& meshes, const std::filesystem::path& dir,
                                BakeStats* stats = nullptr);

}  // namespace s3d
