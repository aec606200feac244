#include "render/probe/probe_cache.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <unistd.h>

#include "render/probe/volume_grid.h"

namespace s3d {
namespace {

constexpr char kMagic[8] = {'S', '3', 'D', 'P', 'R', 'O', 'B', '1'};
constexpr std::uint64_t kFormatVersion = 2;  // bump when the bake's math changes (2: shadowed captures)

struct Hasher {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  template <class T>
  void pod(const T& v) {
    bytes(&v, sizeof v);
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(v.size());
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
  }
  void str(const std::string& s) {
    pod(s.size());
    bytes(s.data(), s.size());
  }
};

void hashTexture(Hasher& h, const ProceduralTexture& t) {
  h.pod(t.kind), h.pod(t.colorA), h.pod(t.colorB), h.pod(t.periodM), h.pod(t.stripeAxis), h.pod(t.octaves), h.pod(t.seed);
}

struct Writer {
  std::ofstream& o;
  void bytes(const void* p, std::size_t n) { o.write(static_cast<const char*>(p), std::streamsize(n)); }
  template <class T>
  void pod(const T& v) { bytes(&v, sizeof v); }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(std::uint64_t(v.size()));
    if (!v.empty()) bytes(v.data(), v.size() * sizeof(T));
  }
};

struct Reader {
  std::ifstream& in;
  bool ok = true;
  void bytes(void* p, std::size_t n) {
    in.read(static_cast<char*>(p), std::streamsize(n));
    ok = ok && bool(in);
  }
  template <class T>
  T pod() {
    T v{};
    bytes(&v, sizeof v);
    return v;
  }
  template <class T>
  bool vec(std::vector<T>& v, std::size_t expected) {
    if (pod<std::uint64_t>() != expected) return ok = false;
    v.resize(expected);
    if (expected) bytes(v.data(), expected * sizeof(T));
    return ok;
  }
};

}  // namespace

std::uint64_t probeBakeKey(const Scene& scene, std::span<const DrawItem> staticItems) {
  Hasher h;
  h.pod(kFormatVersion);
  for (const DrawItem& d : staticItems) {
    h.vec(d.mesh->positions), h.vec(d.mesh->normals), h.vec(d.mesh->uvs), h.vec(d.mesh->indices);
    h.pod(d.modelToWorld), h.pod(d.objectId), h.pod(d.materialId);
  }
  for (const Material& m : scene.materials) {
    hashTexture(h, m.albedo);
    h.pod(m.emissive), h.pod(m.specular), h.pod(m.shininess), h.pod(m.reflective);
  }
  h.pod(scene.sun.direction), h.pod(scene.sun.color), h.pod(scene.sun.intensity);
  h.pod(scene.sky.zenith), h.pod(scene.sky.horizon), h.pod(scene.sky.intensity);
  h.pod(scene.camera.farZ);
  const ProbeScene& p = scene.probes;
  h.pod(p.faceSize), h.pod(p.dering), h.pod(p.invalidBackFaceShare), h.pod(p.globalCaptured), h.pod(p.globalPosition);
  for (const ProbeVolumeDesc& v : p.volumes) {
    h.pod(v.center), h.pod(v.rotation), h.pod(v.size), h.pod(v.probes), h.pod(v.fade), h.pod(v.ambient);
    h.pod(v.environment), h.pod(v.environmentOf);
    for (const ProbeDirectionalLight& l : v.directional) h.pod(l.direction), h.pod(l.color), h.pod(l.intensity);
    h.pod(v.directional.size());
  }
  h.pod(p.volumes.size());
  return h.h;
}

std::filesystem::path defaultProbeCacheDir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "s3d" / "probes";
  if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".cache" / "s3d" / "probes";
  return std::filesystem::path(".s3d-cache") / "probes";
}

std::filesystem::path probeCacheFile(const std::filesystem::path& dir, std::uint64_t key) {
  char name[40];
  std::snprintf(name, sizeof name, "%016llx.probes", static_cast<unsigned long long>(key));
  return dir / name;
}

void writeProbeCache(const std::filesystem::path& file, std::uint64_t key, const ProbeField& field) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  const std::filesystem::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream o(tmp, std::ios::binary | std::ios::trunc);
    if (!o) throw std::runtime_error(tmp.string() + ": cannot write the probe cache");
    Writer w{o};
    w.bytes(kMagic, sizeof kMagic);
    w.pod(key);
    w.pod(field.global);
    w.pod(std::uint64_t(field.baked.size()));
    for (std::size_t v = 0; v < field.baked.size(); ++v) {
      const BakedVolume& b = field.baked[v];
      w.vec(b.sh[0]), w.vec(b.sh[1]), w.vec(b.valid), w.vec(b.sunVisibility);
      const Cubemap& c = field.environments[v];
      w.pod(std::int32_t(c.size));
      for (int f = 0; f < 6 && c.size > 0; ++f)
        for (int j = 0; j < c.size; ++j) w.bytes(c.faces[size_t(f)].ptr(j), size_t(c.size) * sizeof(cv::Vec3f));
    }
    if (!o.flush()) throw std::runtime_error(tmp.string() + ": cannot write the probe cache");
  }
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw std::runtime_error(file.string() + ": cannot write the probe cache: " + ec.message());
}

bool readProbeCache(ProbeField& out, const std::filesystem::path& file, std::uint64_t key, const Scene& scene) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  Reader r{in};
  char magic[8];
  r.bytes(magic, sizeof magic);
  if (!r.ok || std::memcmp(magic, kMagic, sizeof magic) != 0 || r.pod<std::uint64_t>() != key) return false;
  ProbeField f;
  f.global = r.pod<std::array<Sh9, 2>>();
  f.volumes = scene.probes.volumes;
  if (r.pod<std::uint64_t>() != f.volumes.size()) return false;
  f.baked.resize(f.volumes.size());
  f.environments.resize(f.volumes.size());
  for (std::size_t v = 0; v < f.volumes.size() && r.ok; ++v) {
    const std::size_t n = probeCount(f.volumes[v]);
    BakedVolume& b = f.baked[v];
    if (!r.vec(b.sh[0], n) || !r.vec(b.sh[1], n) || !r.vec(b.valid, n) || !r.vec(b.sunVisibility, n)) return false;
    const int size = r.pod<std::int32_t>();
    if (size < 0 || size > 4096) return false;
    if (size > 0) {
      allocateCubemap(f.environments[v], size);
      for (int face = 0; face < 6; ++face)
        for (int j = 0; j < size; ++j) r.bytes(f.environments[v].faces[size_t(face)].ptr(j), size_t(size) * sizeof(cv::Vec3f));
    }
  }
  if (!r.ok || in.peek() != std::char_traits<char>::eof()) return false;
  out = std::move(f);
  return true;
}

ProbeField loadOrBakeProbeField(const Scene& scene, const SceneMeshes& meshes, const std::filesystem::path& dir,
                                BakeStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  if (dir.empty()) return bakeProbeField(scene, meshes, stats);
  const std::uint64_t key = probeBakeKey(scene, staticDrawItems(scene, meshes));
  const std::filesystem::path file = probeCacheFile(dir, key);
  ProbeField field;
  if (readProbeCache(field, file, key, scene)) {
    if (stats) {
      *stats = BakeStats{};
      stats->fromCache = true;
      for (const BakedVolume& b : field.baked)
        for (std::uint8_t ok : b.valid) stats->invalid += !ok;
      stats->ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    }
    return field;
  }
  field = bakeProbeField(scene, meshes, stats);
  writeProbeCache(file, key, field);
  return field;
}

}  // namespace s3d
