// s3d render: renders a clip (clips/*.json) frame by frame. Per frame it writes
// DIR/center.####.exr (half RGBA + float Z + float object id, the rig in the header so that
// `s3d convert` needs no rig flags) and DIR/display.####.png (tone-mapped sRGB); with
// --truth the true eyes DIR/left.####.exr and DIR/right.####.exr (same channels); with
// --stereo the eyes s3d synthesizes from the center view, DIR/synth/left.####.exr and
// DIR/synth/right.####.exr. Frames are rendered in order: exposure adapts from frame to
// frame, starting at the first frame rendered.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/clip_frames.h"
#include "cli/commands.h"
#include "cli/render_output.h"
#include "cli/stereo_options.h"
#include "io/sequence.h"
#include "render/frame/render_frame.h"
#include "render/probe/probe_cache.h"
#include "render/scene/clip_parser.h"
#include "stereo/reproject.h"

namespace s3d::cli {
namespace {

struct RenderOptions {
  std::string clip;
  std::string outputDir;
  std::string framesText;
  FrameSettings frame;
  bool stereo = false;
  bool quiet = false;
  std::optional<int> threads;
  std::string probeCache = defaultProbeCacheDir().string();  // empty: no cache
};

int runRender(const RenderOptions& o) {
  const auto threadLimit = limitThreads(o.threads);
  const Scene scene = loadClip(o.clip);
  const std::vector<int> frames = clipFrames(o.framesText, scene, o.clip);
  const SceneMeshes meshes = buildMeshes(scene);
  const std::filesystem::path dir(o.outputDir);
  ProbeField probes;
  FrameSettings settings = o.frame;
  if (scene.probes.enabled) {
    BakeStats bake;
    probes = loadOrBakeProbeField(scene, meshes, o.probeCache, &bake);
    settings.probes = &probes;
    if (!o.quiet) {
      if (bake.fromCache)
        std::printf("probes: loaded from the cache in %.0f ms (%zu invalid replaced)\n", bake.ms, bake.invalid);
      else
        std::printf("probes: %zu cubemaps captured in %.0f ms (%zu invalid replaced)\n", bake.captured, bake.ms, bake.invalid);
    }
  }

  AdaptationState adaptation;
  RenderedFrame rf;
  std::vector<EyeResult> synth;
  for (int frame : frames) {
    const auto start = std::chrono::steady_clock::now();
    renderFrame(rf, scene, meshes, frame, settings, adaptation);
    writeRenderedFrame(dir, rf, scene, settings);
    double stereoMs = 0;
    if (o.stereo) stereoMs = writeSynthesizedEyes(dir / "synth", rf, scene, synth);
    if (!o.quiet) {
      const double totalMs =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      const ViewTimes& t = rf.center.times;
      std::printf("frame %d: center %.1f ms (raster %.1f, shade %.1f, store %.1f)%s, %.0f ms with writing\n",
                  frame, t.rasterMs + t.shadeMs + t.storeMs, t.rasterMs, t.shadeMs, t.storeMs,
                  o.stereo ? (", stereo " + std::to_string(int(stereoMs + 0.5)) + " ms").c_str() : "",
                  totalMs);
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

Command addRenderCommand(CLI::App& root) {
  auto o = std::make_shared<RenderOptions>();
  FrameSettings& f = o->frame;
  CLI::App* app = root.add_subcommand("render", "Render a clip: center view, optionally the true eyes and the synthesized eyes");
  app->add_option("clip", o->clip, "Clip file (JSON), e.g. clips/track.json")->required()->check(CLI::ExistingFile);
  app->add_option("-o,--output", o->outputDir, "Output folder")->required();
  addClipFrameOptions(*app, o->framesText, f);
  app->add_flag("--truth", f.truth, "Also render the true left and right eyes");
  app->add_flag("--stereo", o->stereo, "Also synthesize both eyes from the center view (DIR/synth/)");
  std::vector<std::pair<std::string, HdrFormat>> formats;
  for (HdrFormat h : allHdrFormats()) formats.emplace_back(std::string(hdrFormatName(h)), h);
  addEnumOption(*app, "--hdr-format", f.format, formats, "Render target format (default 16f)");
  app->add_flag("--no-preexpose", [&f](std::int64_t) { f.preExpose = false; },
                "Store radiance unscaled (no pre-exposure by the previous frame's luminance)");
  addEnumOption(*app, "--probe-lookup", f.probeLookup,
                {{"object", ProbeLookup::Object}, {"vertex", ProbeLookup::Vertex}, {"pixel", ProbeLookup::Pixel}},
                "Light-probe lookup per object at the mesh center (default, as shipped), per vertex or per pixel");
  app->add_option("--probe-cache", o->probeCache, "Folder of the probe capture cache (default " + o->probeCache + ")");
  app->add_flag("--no-probe-cache", [o](std::int64_t) { o->probeCache.clear(); }, "Capture the probes, neither reading nor writing the cache");
  app->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
  app->add_flag("-q,--quiet", o->quiet, "No line per frame");
  return {app, [o] { return runRender(*o); }};
}

}  // namespace s3d::cli
