// Throughput of batch conversion: a 1920x1080 EXR sequence (half RGBA + float Z,
// as `s3d sample` and `s3d render` write it) converted to stereo EXR by `s3d convert`,
// against the same run with conversion off (`--flat`: both eyes are the source view, so
// the run reads, copies and writes exactly the same bytes). Both contenders go through the
// whole command in this process: planning, the read/convert/write pipeline, the atomic
// writes. The ratio of their throughputs says what stereo costs on top of the I/O.
// Run: build/tests/s3d_batch_bench  [S3D_BENCH_FRAMES=N, default 16]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include "cli/commands/commands.h"
#include "cli/pipeline/huge_page_allocator.h"

namespace fs = std::filesystem;

namespace {

int frameCount() {
  const char* n = std::getenv("S3D_BENCH_FRAMES");
  return n ? std::max(1, std::atoi(n)) : 16;
}

// Runs one s3d command line in this process, as main() would; returns its exit code.
int s3d(std::vector<std::string> args) {
  CLI::App app;
  app.require_subcommand(1);
  const std::vector<s3d::cli::Command> commands = {s3d::cli::addConvertCommand(app),
                                                   s3d::cli::addSampleCommand(app)};
  args.insert(args.begin(), "s3d");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  app.parse(int(argv.size()), argv.data());
  for (const auto& c : commands)
    if (c.app->parsed()) return c.run();
  return 1;
}

// The input sequence: the sample scene at 1080p, copied to N numbered frames (the page cache
// holds them, so reading costs decoding, not the disk, for both contenders alike).
const fs::path& inputDir() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("s3d_batch_bench_" + std::to_string(::getpid()));
    fs::create_directories(d / "in");
    s3d({"sample", "--width", "1920", "--height", "1080", "--samples", "1", "-o", (d / "one").string()});
    for (int i = 1; i <= frameCount(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "center.%04d.exr", i);
      fs::copy_file(d / "one" / "center.exr", d / "in" / name, fs::copy_options::overwrite_existing);
    }
    return d;
  }();
  return dir;
}

void BM_ConvertSequence(benchmark::State& state, bool flat, const char* compression) {
  const fs::path& d = inputDir();
  const std::string frames = "1-" + std::to_string(frameCount());
  std::vector<std::string> args = {"convert", "--color", (d / "in" / "center.####.exr").string(),
                                   "--frames", frames, "--layout", "stereo-exr", "--quiet",
                                   "--exr-compression", compression,
                                   "-o", (d / (flat ? "flat" : "stereo") / "stereo.####.exr").string()};
  if (flat) args.push_back("--flat");
  for (auto _ : state)
    if (s3d(args) != 0) state.SkipWithError("s3d convert failed");
  state.counters["fps"] = benchmark::Counter(double(frameCount()) * state.iterations(),
                                             benchmark::Counter::kIsRate);
}

// zip (the default) compresses the two identical views of --flat far better than two real
// eyes, which makes the baseline's writes cheaper; piz costs the same on any content, so its
// pair isolates what the conversion itself costs.
BENCHMARK_CAPTURE(BM_ConvertSequence, zip_flat, true, "zip")
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1)->Repetitions(3);
BENCHMARK_CAPTURE(BM_ConvertSequence, zip_stereo, false, "zip")
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1)->Repetitions(3);
BENCHMARK_CAPTURE(BM_ConvertSequence, piz_flat, true, "piz")
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1)->Repetitions(3);
BENCHMARK_CAPTURE(BM_ConvertSequence, piz_stereo, false, "piz")
    ->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1)->Repetitions(3);

class MedianReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> seconds;  // median real time per benchmark
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median")
        seconds[r.run_name.function_name + "/" + r.run_name.args] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  cv::Mat::setDefaultAllocator(s3d::cli::hugePageAllocator());  // as the s3d executable
  benchmark::Initialize(&argc, argv);
  MedianReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (const char* c : {"zip", "piz"}) {
    double flat = 0, stereo = 0;
    for (const auto& [name, s] : reporter.seconds) {
      if (name.find(std::string(c) + "_flat") != std::string::npos) flat = s;
      if (name.find(std::string(c) + "_stereo") != std::string::npos) stereo = s;
    }
    if (flat > 0 && stereo > 0)
      std::printf("%s, %d frames 1920x1080: stereo %.2f fps, conversion off %.2f fps: throughput ratio %.3f\n", c,
                  frameCount(), frameCount() / stereo, frameCount() / flat, flat / stereo);
  }
  benchmark::Shutdown();
  std::error_code ec;
  fs::remove_all(inputDir(), ec);
  return 0;
}
