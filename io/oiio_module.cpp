#include "io/oiio_module.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "io/image_io.h"
#include "io/io_error.h"

#ifndef S3D_OIIO_MODULE_BUILT_PATH
#error "S3D_OIIO_MODULE_BUILT_PATH (the module's path in the build tree) is set by io/CMakeLists.txt"
#endif

// AddressSanitizer's runtime refuses RTLD_DEEPBIND (it must see every malloc): openFlags.
#if defined(__SANITIZE_ADDRESS__)
#define S3D_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define S3D_UNDER_ASAN 1
#endif
#endif

namespace s3d {
namespace {

namespace fs = std::filesystem;

// Lazy binding, as for the libraries s3d links; local, since only the table is looked up.
// RTLD_DEEPBIND makes the module's ~260 libraries look up their symbols in their own tree
// before s3d's: without it every lookup first misses through the ~150 libraries s3d already
// has, and the load took 0.1 s longer than linking OpenImageIO directly (the same number of
// lookups, measured by LD_DEBUG=statistics, each longer). s3d defines no symbol those libraries
// take from it, and the libraries both trees share are loaded once, so each symbol resolves to
// the same definition either way; except a preloaded one (LD_PRELOAD, e.g. another malloc),
// which deep binding would bypass: then, and under AddressSanitizer, the plain lookup is used.
int openFlags() {
#ifdef S3D_UNDER_ASAN
  return RTLD_LAZY | RTLD_LOCAL;
#else
  const char* preload = std::getenv("LD_PRELOAD");
  return RTLD_LAZY | RTLD_LOCAL | (preload && *preload ? 0 : RTLD_DEEPBIND);
#endif
}

std::string dlerrorText() {
  const char* e = dlerror();
  return e ? e : "unknown dlopen error";
}

// The table of the module at path, or nullptr with why not in *problem. A refused module is
// closed again; a taken one stays loaded for the process.
const oiio::Module* tryLoad(const std::string& path, std::string* problem) {
  void* handle = dlopen(path.c_str(), openFlags());
  if (!handle) {
    *problem = dlerrorText();  // "<path>: cannot open shared object file: ...": path said once
    if (problem->rfind(path + ": ", 0) == 0) problem->erase(0, path.size() + 2);
    return nullptr;
  }
  using Entry = const oiio::Module* (*)();
  const auto entry = reinterpret_cast<Entry>(dlsym(handle, oiio::kEntrySymbol));
  if (!entry) {
    *problem = "no " + std::string(oiio::kEntrySymbol) + " (" + dlerrorText() + ")";
    dlclose(handle);
    return nullptr;
  }
  const oiio::Module* table = entry();
  if (!table || table->version != oiio::kModuleVersion) {
    *problem = "module version " + (table ? std::to_string(table->version) : std::string("none")) +
               ", this s3d needs " + std::to_string(oiio::kModuleVersion) +
               " (a stale build: rebuild s3d_oiio)";
    dlclose(handle);
    return nullptr;
  }
  return table;
}

std::string executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

}  // namespace

std::vector<std::string> oiioModuleCandidates(const char* overrideDir, const std::string& exeDir,
                                              const std::string& builtPath) {
  const fs::path name = fs::path(builtPath).filename();
  std::vector<std::string> paths;
  const auto add = [&](const std::string& p) {
    if (std::find(paths.begin(), paths.end(), p) == paths.end()) paths.push_back(p);
  };
  if (overrideDir && *overrideDir) add((fs::path(overrideDir) / name).lexically_normal().string());
  if (!exeDir.empty()) add((fs::path(exeDir) / name).lexically_normal().string());
  add(fs::path(builtPath).lexically_normal().string());
  return paths;
}

const oiio::Module& loadOiioModule(const std::vector<std::string>& candidates) {
  std::string tried;
  for (const std::string& path : candidates) {
    std::string problem;
    if (const oiio::Module* table = tryLoad(path, &problem)) return *table;
    tried += "\n  " + path + ": " + problem;
  }
  throw IoError("cannot load the OpenImageIO module s3d reads and writes images with; tried:" +
                tried + "\n(S3D_MODULE_DIR names another folder to look in)");
}

const oiio::Module& oiioModule() {
  // Under a lock rather than std::call_once, so that a load that throws is simply tried again
  // by the next call; one lock per image file is nothing beside reading it.
  static std::mutex mutex;
  static const oiio::Module* table = nullptr;
  const std::lock_guard lock(mutex);
  if (!table)
    table = &loadOiioModule(oiioModuleCandidates(std::getenv("S3D_MODULE_DIR"), executableDir(),
                                                 S3D_OIIO_MODULE_BUILT_PATH));
  return *table;
}

const oiio::Module& oiioModuleFor(const std::string& path, int frame) {
  try {
    return oiioModule();
  } catch (const IoError& e) {
    throw ioError(path, frame, e.what());
  }
}

}  // namespace s3d
