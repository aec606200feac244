// Speed of the stereo core against same-run baselines:
// both eyes of a 1920x1080 RGBA float frame + float depth, linear filter, stretch fill,
// against two cv::remap (INTER_LINEAR, same image) and a memcpy of the same bytes
// (source color + depth into each eye's color + depth), at 1 and 2 threads. Every
// contender allocates its outputs once, runs one untimed pass of exactly what it times (the
// first touch of the pages, whose faults are not what it measures, and warm caches and TLBs
// for all alike), then times passes into the same buffers, as a sequence conversion does.
// Also the two ways of storing output rows (OutputStores), and the core at each instruction set
// the CPU has (SSE2, AVX2, AVX-512; stereo/simd/isa.h) side by side.
// Run: build/tests/s3d_bench   (prints ratios after the table)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <random>
#include <set>
#include <string>

#include <opencv2/imgproc.hpp>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "stereo/reproject.h"
#include "stereo/simd/isa.h"

namespace {

constexpr int kW = 1920, kH = 1080;

struct BenchFrame {
  cv::Mat color, depth;
};

// A frame with texture and depth edges: a ground ramp, a far wall, boxes and discs nearer.
const BenchFrame& frame() {
  static const BenchFrame f = [] {
    BenchFrame b;
    b.color.create(kH, kW, CV_32FC4);
    b.depth.create(kH, kW, CV_32FC1);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        float* c = b.color.ptr<float>(y) + 4 * x;
        const float n = u(rng);
        c[0] = 0.5f + 0.5f * std::sin(0.05f * x) * n;
        c[1] = 0.5f + 0.5f * std::cos(0.03f * y) * n;
        c[2] = n;
        c[3] = 1.f;
        float z = y > kH / 2 ? 1.5f * kH / float(2 * y - kH + 1) * 4.f : 40.f;  // ground / wall
        z = std::min(z, 40.f);
        if ((x / 160) % 3 == 1 && (y / 120) % 3 == 1) z = 2.f + float((x / 160) % 5);  // boxes
        const float dx = float(x % 400) - 200.f, dy = float(y % 300) - 150.f;
        if (dx * dx + dy * dy < 80.f * 80.f && (x / 400 + y / 300) % 2 == 0) z = 3.f;  // discs
        b.depth.at<float>(y, x) = z;
      }
    return b;
  }();
  return f;
}

// The same color with slanted planes for depth (inverse depth affine in x, a different
// slope in every band of rows, depth edges between bands of columns): no two neighbouring
// pixels share a shift, so every pixel takes the kernel's general raster path.
const BenchFrame& slantedFrame() {
  static const BenchFrame f = [] {
    BenchFrame b;
    b.color = frame().color;
    b.depth.create(kH, kW, CV_32FC1);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) {
        const float slope = 1e-4f * float(1 + (y / 90) % 7) * ((x / 240) % 2 ? 1.f : -1.f);
        const float w = 0.25f + 0.1f * float((x / 240) % 3) + slope * float(x % 240);  // 1/z
        b.depth.at<float>(y, x) = 1.f / w;
      }
    return b;
  }();
  return f;
}

s3d::StereoRig rig() {
  s3d::StereoRig r;
  r.focalPx = s3d::focalFromFov(60, kW);
  r.interaxial = 0.065;
  r.convergence = 6;
  return r;
}

void bothEyes(benchmark::State& state, const BenchFrame& f, const s3d::ReprojectSettings& settings = {}) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  const s3d::EyeView eyes[2] = {{"left", -0.5}, {"right", 0.5}};
  const s3d::StereoRig r = rig();
  std::vector<s3d::EyeResult> out;  // reused: steady state of a sequence, as for the baselines
  s3d::reproject(out, f.color, f.depth, {}, r, eyes, kW, settings);  // first touch of the pages
  for (auto _ : state) {
    s3d::reproject(out, f.color, f.depth, {}, r, eyes, kW, settings);
    benchmark::DoNotOptimize(out[0].color.data);
  }
}

// The kernels of one instruction set while it lives (what a CPU whose widest set it is runs).
struct AtIsa {
  s3d::Isa was = s3d::activeIsa();
  explicit AtIsa(s3d::Isa isa) { s3d::useIsa(isa); }
  ~AtIsa() { s3d::useIsa(was); }
};

// Names of the per-set benchmarks: BM_StereoBothEyesAtSse2 and so on.
const char* isaTag(s3d::Isa isa) {
  switch (isa) {
    case s3d::Isa::Sse2: return "Sse2";
    case s3d::Isa::Avx2: return "Avx2";
    case s3d::Isa::Avx512: return "Avx512";
  }
  return "?";
}

s3d::ReprojectSettings withStores(s3d::OutputStores stores) {
  s3d::ReprojectSettings s;
  s.stores = stores;
  return s;
}

// The main contender: default settings (output stores chosen by OutputStores::Auto).
void BM_StereoBothEyes(benchmark::State& state) { bothEyes(state, frame()); }

// Finer: the two ways of storing the output rows, whichever Auto picks on this machine.
void BM_StereoBothEyesCached(benchmark::State& state) {
  bothEyes(state, frame(), withStores(s3d::OutputStores::Cached));
}
void BM_StereoBothEyesStreaming(benchmark::State& state) {
  bothEyes(state, frame(), withStores(s3d::OutputStores::Streaming));
}

// Finer: the general path alone (no chains of one shift), to see what content that is not
// made of fronto-parallel surfaces costs. Not one of the three contenders of the comparison.
void BM_StereoBothEyesSlanted(benchmark::State& state) { bothEyes(state, slantedFrame()); }

void BM_TwoRemaps(benchmark::State& state) {
  cv::setNumThreads(int(state.range(0)));
  const auto& f = frame();
  cv::Mat mapX[2], mapY(kH, kW, CV_32FC1), out[2];
  for (int e = 0; e < 2; ++e) {
    mapX[e].create(kH, kW, CV_32FC1);
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x) mapX[e].at<float>(y, x) = float(x) + (e ? 3.25f : -3.25f);
  }
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) mapY.at<float>(y, x) = float(y);
  for (int e = 0; e < 2; ++e)  // first touch of the pages
    cv::remap(f.color, out[e], mapX[e], mapY, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  for (auto _ : state) {
    for (int e = 0; e < 2; ++e) {
      cv::remap(f.color, out[e], mapX[e], mapY, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    }
    benchmark::DoNotOptimize(out[0].data);
  }
  cv::setNumThreads(-1);
}

void BM_MemcpySameBytes(benchmark::State& state) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  const auto& f = frame();
  cv::Mat color[2], depth[2];
  for (int e = 0; e < 2; ++e) {  // allocated once, outside the timed loop
    color[e].create(kH, kW, CV_32FC4);
    depth[e].create(kH, kW, CV_32FC1);
  }
  auto copyFrame = [&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, kH, 16), [&](const tbb::blocked_range<int>& rows) {
      for (int y = rows.begin(); y < rows.end(); ++y)
        for (int e = 0; e < 2; ++e) {
          std::memcpy(color[e].ptr(y), f.color.ptr(y), kW * 16);
          std::memcpy(depth[e].ptr(y), f.depth.ptr(y), kW * 4);
        }
    }, tbb::simple_partitioner());
  };
  copyFrame();  // first touch of the pages, one untimed pass as the other contenders do
  for (auto _ : state) {
    copyFrame();
    benchmark::DoNotOptimize(color[0].data);
  }
}

// With repetitions, also the fastest one: other jobs on a shared machine only ever add time,
// so on a loaded machine the minima compare the contenders more fairly than the medians.
double fastest(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }

BENCHMARK(BM_StereoBothEyes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", fastest);
BENCHMARK(BM_StereoBothEyesCached)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", fastest);
BENCHMARK(BM_StereoBothEyesStreaming)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", fastest);
BENCHMARK(BM_StereoBothEyesSlanted)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", fastest);
BENCHMARK(BM_TwoRemaps)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", fastest);
BENCHMARK(BM_MemcpySameBytes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", fastest);

// Finer: both frames at each instruction set the CPU has (the default runs the widest).
void registerPerIsa() {
  for (const s3d::Isa isa : s3d::kAllIsas) {
    if (!s3d::cpuHas(isa)) continue;
    const std::string tag = isaTag(isa);
    for (const bool slanted : {false, true})
      benchmark::RegisterBenchmark(
          ((slanted ? "BM_StereoBothEyesSlantedAt" : "BM_StereoBothEyesAt") + tag).c_str(),
          [isa, slanted](benchmark::State& state) {
            const AtIsa at(isa);
            bothEyes(state, slanted ? slantedFrame() : frame());
          })
          ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->ComputeStatistics("min", fastest);
  }
}

// Remembers each run's real time so that main() can print the ratios of the same run: the
// median when repetitions give one (also with --benchmark_report_aggregates_only, which
// reports no single runs), else the run itself.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ms, minMs;  // minMs: only with repetitions
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const std::string name = r.run_name.str();
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") {
        ms[name] = r.GetAdjustedRealTime();
        medians.insert(name);
      } else if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "min") {
        minMs[name] = r.GetAdjustedRealTime();
      } else if (r.run_type == Run::RT_Iteration && !medians.count(name)) {
        ms[name] = r.GetAdjustedRealTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }

 private:
  std::set<std::string> medians;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  registerPerIsa();
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  auto getFrom = [](const std::map<std::string, double>& m, const std::string& n) {
    for (const auto& [name, t] : m)
      if (name.rfind(n, 0) == 0) return t;
    return 0.0;
  };
  auto get = [&](const std::string& n) { return getFrom(reporter.ms, n); };
  for (const bool fastestRuns : {false, true}) {
    for (int t : {1, 2}) {
      const auto& m = fastestRuns ? reporter.minMs : reporter.ms;
      const std::string s = "/" + std::to_string(t) + "/real_time";
      const double stereo = getFrom(m, "BM_StereoBothEyes" + s), remap = getFrom(m, "BM_TwoRemaps" + s),
                   copy = getFrom(m, "BM_MemcpySameBytes" + s);
      if (stereo > 0 && remap > 0 && copy > 0)
        std::printf("threads %d%s: stereo %.2f ms = %.2fx two remaps (%.2f ms), %.2fx memcpy (%.2f ms)\n",
                    t, fastestRuns ? " (fastest repetitions)" : "", stereo, stereo / remap, remap,
                    stereo / copy, copy);
    }
  }
  for (int t : {1, 2}) {
    const std::string s = "/" + std::to_string(t) + "/real_time";
    const double cached = get("BM_StereoBothEyesCached" + s), streaming = get("BM_StereoBothEyesStreaming" + s);
    if (cached > 0 && streaming > 0)
      std::printf("threads %d: cached stores %.2f ms, streaming stores %.2f ms (%.2fx)\n", t, cached,
                  streaming, streaming / cached);
    for (const bool slanted : {false, true}) {
      const std::string name = slanted ? "BM_StereoBothEyesSlantedAt" : "BM_StereoBothEyesAt";
      const double sse2 = get(name + isaTag(s3d::Isa::Sse2) + s);
      if (sse2 <= 0) continue;
      std::printf("threads %d, %s frame: SSE2 %.2f ms", t, slanted ? "slanted" : "bench", sse2);
      for (const s3d::Isa isa : {s3d::Isa::Avx2, s3d::Isa::Avx512}) {
        const double ms = get(name + isaTag(isa) + s);
        if (ms > 0)
          std::printf(", %s %.2f ms (%.2fx SSE2)", s3d::nameOf(isa), ms, ms / sse2);
        else if (!s3d::cpuHas(isa))
          std::printf(", %s: not on this CPU", s3d::nameOf(isa));
      }
      std::printf("\n");
    }
  }
  const double s1 = get("BM_StereoBothEyes/1/"), s2 = get("BM_StereoBothEyes/2/");
  if (s1 > 0 && s2 > 0) std::printf("stereo scaling 1 -> 2 threads: %.2fx\n", s1 / s2);
  benchmark::Shutdown();
  return 0;
}
