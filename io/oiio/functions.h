#pragma once
// The module's implementations of the table in io/oiio/module.h (reading in read.cpp, writing
// in write.cpp); entry.cpp gathers them. Internal to the module.

#include "io/oiio/module.h"

namespace s3d::oiio {

Reader* openImage(const char* path, StoredHeader* header, std::string* problem);
bool readPixels(Reader* reader, float* pixels, std::string* problem);
void closeImage(Reader* reader);
bool writeImage(const char* path, const StoredImage& image, const float* pixels, std::string* problem);

}  // namespace s3d::oiio
