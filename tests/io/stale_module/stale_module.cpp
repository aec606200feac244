// A stand-in for an OpenImageIO module left over from an older build: it exports the entry
// point with a version this s3d does not take, and nothing else (OiioModule tests).

#include "io/oiio/module.h"

extern "C" __attribute__((visibility("default"))) const s3d::oiio::Module* s3d_oiio_module() {
  static const s3d::oiio::Module table{s3d::oiio::kModuleVersion + 1, nullptr, nullptr, nullptr,
                                       nullptr};
  return &table;
}
