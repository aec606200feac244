// An output of a run never overwrites one of its inputs, nor another output: `s3d convert`,
// `compare` and `inspect` refuse before they write anything (end to end, each run leaving the
// test's folder byte for byte as it was: the sources unchanged, no output, no temporary), and
// the check itself on names alone (cli/pipeline/output_paths.h).
#include <chrono>
#include <cstdio>
#include <fstream>

#include "batch_test_support.h"
#include "cli/pipeline/output_paths.h"

namespace s3d::test {
namespace {

using cli::RunFile;
using cli::RunFiles;

class OutputPaths : public CliTest {
 protected:
  // Runs `args` (in `cwd` when given) and expects the refusal: exit code 1, an error that holds
  // every part, and the folder of the test exactly as before (names and bytes).
  void expectRefused(const std::string& args, const std::vector<std::string>& parts, const fs::path& cwd = {}) {
    const auto before = folderBytes(dir_);
    ASSERT_FALSE(before.empty());
    const RunResult r = runS3dIn(cwd, args);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    for (const std::string& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << p << " in: " << r.err;
    EXPECT_EQ(filesBelow(dir_), filesOf(before)) << "an output or temporary was created";
    EXPECT_TRUE(folderBytes(dir_) == before) << "a file changed";
  }
  static std::vector<std::string> filesOf(const std::map<std::string, std::string>& files) {
    std::vector<std::string> names;
    for (const auto& [name, bytes] : files) names.push_back(name);
    return names;
  }
  void writeFrame(const fs::path& p) { writeExrFrame(p, makeFrame(64, 32, 10, 5)); }
  // An 8-bit grey PNG of width x height.
  void writeGreyPng(const fs::path& p, int width, int height) {
    ImageToWrite img;
    img.pixels = cv::Mat(height, width, CV_32FC3, cv::Scalar(0.5, 0.5, 0.5));
    img.transfer = Transfer::SRGB;
    writeImage(p.string(), img, 0, PixelType::UInt8);
  }
  void writeDepth(const fs::path& p) {
    ImageToWrite d;
    d.pixels = cv::Mat(32, 64, CV_32F, cv::Scalar(10));
    d.channels = {"Z"};
    writeImage(p.string(), d, 0, PixelType::Float);
  }
};

TEST_F(OutputPaths, RefusesOutputThatIsTheColorInput) {
  const fs::path left = dir_ / "left.exr";
  writeFrame(left);
  expectRefused("convert --color " + q(left) + kRigFlags + " -o " + q(dir_ / "%V.exr"),
                {"s3d: error: the output '" + left.string() + "' (left eye) is the input '" + left.string() +
                 "' (--color): it would be overwritten"});
}

TEST_F(OutputPaths, RefusesOutputThatIsTheDepthInput) {
  const fs::path color = dir_ / "color.exr", depth = dir_ / "right.exr";
  writeFrame(color);
  writeDepth(depth);
  expectRefused("convert --color " + q(color) + " --depth " + q(depth) + kRigFlags + " -o " + q(dir_ / "%V.exr"),
                {"the output '" + depth.string() + "' (right eye) is the input '" + depth.string() + "' (--depth)"});
}

TEST_F(OutputPaths, RefusesOutputThatIsTheInputBehindASymlink) {
  // --color names a link; -o names the file it points to.
  const fs::path real = dir_ / "shot" / "left.exr", link = dir_ / "shot" / "link.exr";
  writeFrame(real);
  fs::create_symlink("left.exr", link);
  expectRefused("convert --color " + q(link) + kRigFlags + " -o " + q(dir_ / "shot" / "%V.exr"),
                {"the output '" + real.string() + "' (left eye) is the input '" + link.string() + "' (--color; both are '" +
                 fs::canonical(real).string() + "')"});
  EXPECT_TRUE(fs::is_symlink(link));
}

TEST_F(OutputPaths, RefusesOutputIntoALinkedFolderThatHoldsTheInput) {
  const fs::path real = dir_ / "shot" / "left.exr";
  writeFrame(real);
  fs::create_directory_symlink("shot", dir_ / "alias");
  expectRefused("convert --color " + q(real) + kRigFlags + " -o " + q(dir_ / "alias" / "%V.exr"),
                {"the output '" + (dir_ / "alias" / "left.exr").string() + "' (left eye) is the input '" + real.string()});
}

TEST_F(OutputPaths, RefusesOutputThatNamesTheInputThroughDotAndDotDot) {
  writeFrame(dir_ / "in" / "left.exr");
  fs::create_directories(dir_ / "work");
  expectRefused("convert --color ../in/left.exr" + kRigFlags + " -o ./../work/../in/%V.exr",
                {"the output './../work/../in/left.exr' (left eye) is the input '../in/left.exr' (--color; both are '" +
                 fs::canonical(dir_ / "in" / "left.exr").string() + "')"},
                dir_ / "work");
}

TEST_F(OutputPaths, RefusesAFramePatternThatHitsAnInputAtTheLastFrameOnly) {
  // in.####.exr pads to four digits, the output's single # does not: 998 and 999 differ
  // (in.998.exr, in.0998.exr), frame 1000 is in.1000.exr in both.
  for (int frame = 998; frame <= 1000; ++frame) {
    char name[32];
    std::snprintf(name, sizeof name, "in.%04d.exr", frame);
    writeFrame(dir_ / name);
  }
  const fs::path last = dir_ / "in.1000.exr";
  expectRefused("convert --color " + q(dir_ / "in.####.exr") + " --frames 998-1000 --eyes left" + kRigFlags + " -o " +
                    q(dir_ / "in.#.exr"),
                {"the output '" + last.string() + "' (frame 1000, left eye) is the input '" + last.string() +
                 "' (--color, frame 1000)"});
}

TEST_F(OutputPaths, RefusesAVideoOutputThatIsTheVideoInput) {
  writeBarVideos(dir_, 4, 24, 0);
  const fs::path color = dir_ / "color.mkv";
  expectRefused("convert --color " + q(color) + " --depth " + q(dir_ / "depth.mkv") +
                    " --depth-kind inverse --near 1 --far 100" + kRigFlags + " --layout sbs -o " + q(color),
                {"the output '" + color.string() + "' (-o) is the input '" + color.string() + "' (--color)"});
}

TEST_F(OutputPaths, RefusesStatsThatIsTheSummary) {
  const fs::path left = dir_ / "in" / "left.exr", json = dir_ / "out" / "run.json";
  writeFrame(left);
  expectRefused("convert --color " + q(left) + kRigFlags + " --stats " + q(json) + " --summary " + q(json) + " -o " +
                    q(dir_ / "out" / "%V.exr"),
                {"the outputs '" + json.string() + "' (--stats) and '" + json.string() +
                 "' (--summary) are one file: one would overwrite the other"});
}

TEST_F(OutputPaths, RefusesStatsThatIsAnEyeOutput) {
  const fs::path left = dir_ / "in" / "left.exr", eye = dir_ / "out" / "right.exr";
  writeFrame(left);
  expectRefused("convert --color " + q(left) + kRigFlags + " --stats " + q(eye) + " -o " + q(dir_ / "out" / "%V.exr"),
                {"the outputs '" + eye.string() + "' (--stats) and '" + eye.string() + "' (right eye) are one file"});
}

TEST_F(OutputPaths, RefusesDiagnosticsThatAreAnEyeOutput) {
  const fs::path left = dir_ / "in" / "left.exr", holes = dir_ / "out" / "left.holes.png";
  writeFrame(left);
  expectRefused("convert --color " + q(left) + kRigFlags + " --diagnostics " + q(dir_ / "out") + " -o " +
                    q(dir_ / "out" / "%V.holes.png"),
                {"the outputs '" + holes.string() + "' (left eye) and '" + holes.string() + "' (--diagnostics)"});
}

TEST_F(OutputPaths, RefusesOutputThatIsAFrameOfTheOverlayPattern) {
  writeSequence(dir_ / "in", 1, 2);
  ImageToWrite hud;
  hud.pixels = cv::Mat(32, 64, CV_32FC4, cv::Scalar(1, 1, 1, 0.5));
  hud.channels = {"R", "G", "B", "A"};
  hud.transfer = Transfer::SRGB;
  for (const char* name : {"hud.0001.png", "hud.0002.png"}) writeImage((dir_ / name).string(), hud, 0, PixelType::UInt8);
  const fs::path first = dir_ / "hud.0001.png";
  expectRefused("convert --color " + q(seqPattern(dir_ / "in")) + " --frames 1-2 --eyes right" + kRigFlags +
                    " --overlay " + q(dir_ / "hud.####.png") + " -o " + q(dir_ / "hud.000#.png"),
                {"the output '" + first.string() + "' (frame 1, right eye) is the input '" + first.string() +
                 "' (--overlay, frame 1)"});
}

TEST_F(OutputPaths, CompareRefusesAHeatmapThatIsTheSynthesizedInput) {
  const fs::path synth = dir_ / "synth.png", truth = dir_ / "truth.png";
  writeGreyPng(synth, 8, 8);
  writeGreyPng(truth, 8, 8);
  expectRefused("compare " + q(synth) + " " + q(truth) + " --heatmap " + q(synth),
                {"the output '" + synth.string() + "' (--heatmap) is the input '" + synth.string() + "' (SYNTH)"});
}

TEST_F(OutputPaths, CompareRefusesJsonThatIsTheHeatmap) {
  const fs::path synth = dir_ / "synth.png", truth = dir_ / "truth.png", out = dir_ / "out" / "e.png";
  writeGreyPng(synth, 8, 8);
  writeGreyPng(truth, 8, 8);
  expectRefused("compare " + q(synth) + " " + q(truth) + " --json " + q(out) + " --heatmap " + q(out),
                {"the outputs '" + out.string() + "' (--json) and '" + out.string() + "' (--heatmap) are one file"});
}

TEST_F(OutputPaths, InspectRefusesAPreviewThatIsTheColorInput) {
  const fs::path color = dir_ / "left.png", depth = dir_ / "depth.exr";
  writeGreyPng(color, 64, 32);
  writeDepth(depth);
  expectRefused("inspect --color " + q(color) + " --depth " + q(depth) + kRigFlags + " -o " + q(dir_),
                {"the output '" + color.string() + "' (left preview) is the input '" + color.string() + "' (--color)"});
}

TEST_F(OutputPaths, OutputsBesideTheirInputsStillConvert) {
  // The same folder, other names: nothing to refuse.
  const fs::path center = dir_ / "center.exr";
  writeFrame(center);
  const RunResult r = runS3d("convert --color " + q(center) + kRigFlags + " --stats " + q(dir_ / "stats.json") +
                             " -o " + q(dir_ / "%V.exr"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(filesBelow(dir_), (std::vector<std::string>{"center.exr", "left.exr", "right.exr", "stats.json"}));
}

// The check on names alone.

RunFiles sequenceFiles(const fs::path& dir, int frames, int hitFrame) {
  RunFiles files;
  for (int f = 1; f <= frames; ++f) files.frames.push_back(f);
  auto name = [dir](const char* stem, int f) {
    char n[64];
    std::snprintf(n, sizeof n, "%s.%06d.exr", stem, f);
    return (dir / n).string();
  };
  files.frameInputs = [name](int f) {
    return std::vector<RunFile>{{name("color", f), "--color", f}, {name("depth", f), "--depth", f}};
  };
  // Each frame's eyes; at hitFrame the right eye is the color input of frame 1.
  files.frameOutputs = [name, hitFrame](int f) {
    return std::vector<RunFile>{{name("left", f), "left eye", f},
                                {f == hitFrame ? name("color", 1) : name("right", f), "right eye", f}};
  };
  return files;
}

TEST(OutputPathsCheck, FindsAnInputHitAtTheLastOfAHundredThousandFrames) {
  const fs::path dir = testTempDir("OutputPathsCheck");
  constexpr int kFrames = 100000;
  EXPECT_NO_THROW(cli::checkRunFiles(sequenceFiles(dir, kFrames, 0)));
  const auto start = std::chrono::steady_clock::now();
  try {
    cli::checkRunFiles(sequenceFiles(dir, kFrames, kFrames));
    FAIL() << "not refused";
  } catch (const cli::OptionError& e) {
    const std::string color1 = (dir / "color.000001.exr").string();
    EXPECT_EQ(std::string(e.what()), "the output '" + color1 + "' (frame 100000, right eye) is the input '" + color1 +
                                         "' (--color, frame 1): it would be overwritten");
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("checked %d frames (4 files each) in %.2f s\n", kFrames, s);
}

TEST(OutputPathsCheck, FindsAHitAfterFramesListMoreFilesThanTheFirst) {
  // The first frame lists one output, the others 20: the table grows past its first estimate
  // and still holds every file (the last output of the last frame is an output of frame 2).
  RunFiles files;
  for (int f = 1; f <= 2000; ++f) files.frames.push_back(f);
  files.frameOutputs = [](int f) {
    std::vector<RunFile> list;
    for (int i = 0; i < (f == 1 ? 1 : 20); ++i) {
      const int frame = f == 2000 && i == 19 ? 2 : f;
      list.push_back({"out/" + std::to_string(frame) + "." + std::to_string(i) + ".png", "--heatmap", f});
    }
    return list;
  };
  try {
    cli::checkRunFiles(files);
    FAIL() << "not refused";
  } catch (const cli::OptionError& e) {
    EXPECT_EQ(std::string(e.what()), "the outputs 'out/2.19.png' (frame 2, --heatmap) and 'out/2.19.png' (frame 2000, "
                                     "--heatmap) are one file: one would overwrite the other");
  }
}

TEST(OutputPathsCheck, InputsMayShareAFile) {
  RunFiles files;
  files.inputs = {{"shot.exr", "--color", std::nullopt}, {"./shot.exr", "--depth", std::nullopt}};
  files.outputs = {{"left.exr", "left eye", std::nullopt}, {"right.exr", "right eye", std::nullopt}};
  EXPECT_NO_THROW(cli::checkRunFiles(files));
}

TEST(OutputPathsCheck, RefusesTwoOutputsOfOneFrameThatAreOneFile) {
  RunFiles files;
  files.frames = {7};
  files.frameOutputs = [](int f) {
    return std::vector<RunFile>{{"out/a.png", "left eye", f}, {"out/x/../a.png", "--diagnostics", f}};
  };
  EXPECT_THROW(cli::checkRunFiles(files), cli::OptionError);
}

TEST(OutputPathsCheck, ResolvedPathIsAbsoluteNormalAndThroughLinks) {
  const fs::path dir = testTempDir("OutputPathsCheck.Resolve");
  fs::remove_all(dir);
  fs::create_directories(dir / "real");
  fs::create_directory_symlink("real", dir / "alias");
  std::ofstream(dir / "real" / "file") << "x";
  fs::create_symlink("real/file", dir / "link");
  const std::string file = fs::canonical(dir / "real" / "file").string();
  EXPECT_EQ(cli::resolvedPath((dir / "alias" / "file").string()), file);
  EXPECT_EQ(cli::resolvedPath((dir / "link").string()), file);
  EXPECT_EQ(cli::resolvedPath((dir / "alias" / "new" / ".." / "file").string()), file);
  EXPECT_EQ(cli::resolvedPath((dir / "alias" / "absent.exr").string()), fs::canonical(dir / "real").string() + "/absent.exr");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace s3d::test
