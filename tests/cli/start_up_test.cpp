// End-to-end tests of what an s3d process loads: OpenImageIO (and the ~260 libraries it brings)
// only once a command reads or writes an image file, through the module next to the binary.
// The dynamic linker's own log (LD_DEBUG=files) lists every object it maps.

#include <filesystem>
#include <string>

#include "cli_test_support.h"

namespace s3d::test {
namespace {

bool mentions(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(StartUp, HelpMapsNoOpenImageIO) {
  const RunResult r = runS3dWithEnv("LD_DEBUG=files", "--help");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  // The log names the libraries s3d does link, so an empty log cannot pass.
  ASSERT_TRUE(mentions(r.err, "file=libtbb")) << r.err.substr(0, 2000);
  EXPECT_FALSE(mentions(r.err, "libOpenImageIO"));
  EXPECT_FALSE(mentions(r.err, "s3d_oiio"));
}

TEST(StartUp, ModuleSitsNextToTheBinary) {
  EXPECT_EQ(fs::path(S3D_OIIO_MODULE).parent_path(), fs::path(S3D_BINARY).parent_path());
  EXPECT_TRUE(fs::exists(S3D_OIIO_MODULE));
}

class StartUpImage : public CliTest {};

TEST_F(StartUpImage, ReadingAnImageLoadsTheModuleBesideTheBinary) {
  writeExrFrame(dir_ / "in.exr", makeFrame(16, 8, 6.f));
  const RunResult r = runS3dWithEnv(
      "LD_DEBUG=files", "convert --color " + q(dir_ / "in.exr") + kRigFlags + " -o " + q(dir_ / "out.exr"));
  ASSERT_EQ(r.exitCode, 0) << r.err.substr(r.err.size() > 4000 ? r.err.size() - 4000 : 0);
  EXPECT_TRUE(mentions(r.err, "file=" + fs::path(S3D_OIIO_MODULE).lexically_normal().string()));
  EXPECT_TRUE(mentions(r.err, "file=libOpenImageIO"));
  EXPECT_TRUE(fs::exists(dir_ / "out.exr"));
}

// S3D_MODULE_DIR is looked in before the binary's folder.
TEST_F(StartUpImage, ModuleDirVariableComesFirst) {
  const fs::path own = dir_ / "modules";
  fs::create_directories(own);
  const fs::path name = fs::path(S3D_OIIO_MODULE).filename();
  fs::copy_file(S3D_OIIO_MODULE, own / name);
  writeExrFrame(dir_ / "in.exr", makeFrame(16, 8, 6.f));
  const RunResult r =
      runS3dWithEnv("LD_DEBUG=files S3D_MODULE_DIR=" + q(own),
                    "convert --color " + q(dir_ / "in.exr") + kRigFlags + " -o " + q(dir_ / "out.exr"));
  ASSERT_EQ(r.exitCode, 0) << r.err.substr(r.err.size() > 4000 ? r.err.size() - 4000 : 0);
  EXPECT_TRUE(mentions(r.err, "file=" + (own / name).string()));
}

}  // namespace
}  // namespace s3d::test
