// Finding and loading the OpenImageIO module (io/oiio_module.h): the search order, a clear
// error naming every path tried, a stale module refused. Reading and writing through the module
// are the rest of tests/io (read_frame_test, image_write_test).

#include "io/oiio_module.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "io/image_io.h"
#include "test_files.h"

namespace s3d {
namespace {

bool mentions(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The message of the IoError that loading `candidates` throws, or "" when it loads.
std::string loadError(const std::vector<std::string>& candidates) {
  try {
    loadOiioModule(candidates);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

TEST(OiioModule, LooksInTheVariablesFolderThenBesideTheBinaryThenInTheBuildTree) {
  EXPECT_EQ(oiioModuleCandidates("/opt/mods", "/usr/bin", "/build/cli/s3d_oiio.so"),
            (std::vector<std::string>{"/opt/mods/s3d_oiio.so", "/usr/bin/s3d_oiio.so",
                                      "/build/cli/s3d_oiio.so"}));
}

TEST(OiioModule, LeavesOutAnUnsetVariableAndRepeats) {
  EXPECT_EQ(oiioModuleCandidates(nullptr, "/build/cli", "/build/cli/s3d_oiio.so"),
            std::vector<std::string>{"/build/cli/s3d_oiio.so"});
  EXPECT_EQ(oiioModuleCandidates("", "/build/cli/", "/build/tests/../cli/s3d_oiio.so"),
            std::vector<std::string>{"/build/cli/s3d_oiio.so"});
}

TEST(OiioModule, MissingModuleNamesEveryPathTriedAndWhy) {
  test::TestDir dir;
  const std::string absent = dir.file("absent/s3d_oiio.so");
  const std::string notElf = dir.file("s3d_oiio.so");
  std::ofstream(notElf) << "not a shared object\n";
  const std::string msg = loadError({absent, notElf});
  ASSERT_FALSE(msg.empty());
  EXPECT_TRUE(mentions(msg, "cannot load the OpenImageIO module")) << msg;
  // dlerror()'s text, without the path it repeats
  EXPECT_TRUE(mentions(msg, "\n  " + absent + ": cannot open shared object file: No such file")) << msg;
  EXPECT_TRUE(mentions(msg, "\n  " + notElf + ": ")) << msg;
  EXPECT_TRUE(mentions(msg, "invalid ELF header") || mentions(msg, "file too short")) << msg;
  EXPECT_TRUE(mentions(msg, "S3D_MODULE_DIR")) << msg;
}

TEST(OiioModule, StaleModuleIsRefusedWithBothVersions) {
  const std::string msg = loadError({S3D_STALE_MODULE});
  EXPECT_TRUE(mentions(msg, std::string(S3D_STALE_MODULE) + ": module version " +
                                std::to_string(oiio::kModuleVersion + 1) + ", this s3d needs " +
                                std::to_string(oiio::kModuleVersion)))
      << msg;
}

// A refused candidate does not stop the search: the next usable module is taken.
TEST(OiioModule, TakesTheFirstUsableCandidate) {
  const oiio::Module& m = loadOiioModule({S3D_STALE_MODULE, S3D_OIIO_MODULE});
  EXPECT_EQ(m.version, oiio::kModuleVersion);
  EXPECT_EQ(&m, &oiioModule()) << "one module per process, whichever path named it";
}

// OIIO's problem with a file comes back across the module as text, and io/ puts the frame and
// file in front, as everywhere in io/.
TEST(OiioModule, ReadErrorsKeepFrameAndFile) {
  test::TestDir dir;
  const std::string path = dir.file("broken.exr");
  std::ofstream(path) << "not an image\n";
  try {
    readImage(path, 7);
    FAIL() << "read a broken file";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("frame 7: " + path + ": cannot open: ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace s3d
