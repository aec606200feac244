#include "render/shadow/lightmap_cache.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace s3d {
namespace {

constexpr char kMagic[8] = {'S', '3', 'D', 'L', 'M', 'A', 'P', '1'};

template <class T>
void put(std::ofstream& o, const T& v) { o.write(reinterpret_cast<const char*>(&v), sizeof v); }
template <class T>
void putVec(std::ofstream& o, const std::vector<T>& v) { o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T))); }
template <class T>
bool get(std::ifstream& in, T& v) { return bool(in.read(reinterpret_cast<char*>(&v), sizeof v)); }
template <class T>
bool getVec(std::ifstream& in, std::vector<T>& v, std::size_t n) {
  v.resize(n);
  return bool(in.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T))));
}

}  // namespace

std::filesystem::path lightmapCachePath(const std::filesystem::path& dir, std::uint64_t key) {
  char name[40];
  std::snprintf(name, sizeof name, "lightmap-%016llx.bin", static_cast<unsigned long long>(key));
  return dir / name;
}

bool readLightmap(Lightmap& out, const std::filesystem::path& file, std::uint64_t key) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  char magic[8];
  std::uint64_t fileKey = 0, charts = 0, slots = 0;
  if (!in.read(magic, 8) || std::string(magic, 8) != std::string(kMagic, 8)) return false;
  if (!get(in, fileKey) || fileKey != key || !get(in, charts) || !get(in, slots) || charts > (1u << 24) || slots > (1u << 28))
    return false;
  Lightmap lm;
  lm.key = key;
  if (!getVec(in, lm.chartOf, slots)) return false;
  lm.charts.resize(charts);
  for (LightmapChart& c : lm.charts) {
    if (!get(in, c.objectId) || !get(in, c.axis) || !get(in, c.u0) || !get(in, c.v0) || !get(in, c.texelM) ||
        !get(in, c.width) || !get(in, c.height) || c.width < 1 || c.height < 1 || c.width > 65536 || c.height > 65536)
      return false;
    const std::size_t n = std::size_t(c.width) * c.height;
    if (!getVec(in, c.sunVisibility, n) || !getVec(in, c.bounce, n) || !getVec(in, c.covered, n)) return false;
  }
  for (int i : lm.chartOf)
    if (i < -1 || i >= int(charts)) return false;
  out = std::move(lm);
  return true;
}

void writeLightmap(const Lightmap& lm, const std::filesystem::path& file) {
  const std::filesystem::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) throw std::runtime_error(tmp.string() + ": cannot write the lightmap cache");
    o.write(kMagic, 8);
    put(o, lm.key);
    put(o, std::uint64_t(lm.charts.size()));
    put(o, std::uint64_t(lm.chartOf.size()));
    putVec(o, lm.chartOf);
    for (const LightmapChart& c : lm.charts) {
      put(o, c.objectId), put(o, c.axis), put(o, c.u0), put(o, c.v0), put(o, c.texelM), put(o, c.width), put(o, c.height);
      putVec(o, c.sunVisibility), putVec(o, c.bounce), putVec(o, c.covered);
    }
    if (!o.flush()) throw std::runtime_error(tmp.string() + ": cannot write the lightmap cache");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw std::runtime_error(file.string() + ": cannot write the lightmap cache: " + ec.message());
}

Lightmap loadOrBakeLightmap(const std::filesystem::path& dir, const Scene& scene, const SceneMeshes& meshes,
                            const LightmapSettings& s, bool& fromCache) {
  const std::uint64_t key = lightmapKey(scene, meshes, s);
  const std::filesystem::path file = lightmapCachePath(dir, key);
  Lightmap lm;
  if (readLightmap(lm, file, key)) {
    fromCache = true;
    return lm;
  }
  fromCache = false;
  lm = bakeLightmap(scene, meshes, s);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the lightmap cache folder: " + ec.message());
  writeLightmap(lm, file);
  return lm;
}

}  // namespace s3d
