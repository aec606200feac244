// The module's one exported symbol: the table io/ looks up after dlopen() (io/oiio_module.cpp).
// Everything else in the module is hidden (CXX_VISIBILITY_PRESET in io/CMakeLists.txt).

#include "io/oiio/functions.h"

extern "C" __attribute__((visibility("default"))) const s3d::oiio::Module* s3d_oiio_module() {
  static const s3d::oiio::Module table{s3d::oiio::kModuleVersion, s3d::oiio::openImage,
                                       s3d::oiio::readPixels, s3d::oiio::closeImage,
                                       s3d::oiio::writeImage};
  return &table;
}
