#pragma once
// Finding and loading the OpenImageIO module (io/oiio/module.h) on the first image read or
// write, so that s3d itself links no OpenImageIO. Internal to io/.

#include <string>
#include <vector>

#include "io/oiio/module.h"

namespace s3d {

// Where to look for the module, in order, without repeats: overrideDir (the S3D_MODULE_DIR
// variable; null or empty: none), the running executable's folder, then builtPath (the
// module's path in the build tree). The file name in the folders is builtPath's.
std::vector<std::string> oiioModuleCandidates(const char* overrideDir, const std::string& exeDir,
                                              const std::string& builtPath);

// dlopen()s the first candidate that loads and exports a table of kModuleVersion, and keeps it
// loaded. Throws IoError naming every path tried with what went wrong there (dlerror(), a
// missing entry symbol, another version).
const oiio::Module& loadOiioModule(const std::vector<std::string>& candidates);

// The module found through oiioModuleCandidates($S3D_MODULE_DIR, dirname of /proc/self/exe,
// the build tree's path), loaded once for the process (thread-safe). Throws IoError like
// loadOiioModule, again on each call until a load succeeds.
const oiio::Module& oiioModule();

// oiioModule() for reading or writing `path`: a failure's message starts with the frame and path.
const oiio::Module& oiioModuleFor(const std::string& path, int frame);

}  // namespace s3d
