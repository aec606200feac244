// s3d render: renders a clip (clips/*.json) frame by frame. Per frame it writes
// DIR/center.####.exr (half RGBA + float Z + float object id, the rig in the header so that
// `s3d convert` needs no rig flags) and DIR/display.####.png (tone-mapped sRGB); with
// --truth the true eyes DIR/left.####.exr and DIR/right.####.exr (same channels); with
// --stereo the eyes s3d synthesizes from the center view: DIR/synth/left.####.exr and
// DIR/synth/right.####.exr (linear, the center EXR's radiance reprojected, as `s3d convert` of it
// gives) and the finished DIR/synth/left.####.png and DIR/synth/right.####.png, made by the
// stereo stage of the post chain at --stereo-at (cli/pipeline/stereo_stage.h). With --truth the
// true eyes also get their finished left.####.png and right.####.png. Frames are rendered in order: exposure adapts from frame to
// frame, starting at the first frame rendered. Shadows (cascades, mask, proxies, lightmaps)
// are on and run where the scene has what they need; post effects are opt-in; --explain
// prints each frame's passes with why they ran or not and their times. SIGINT / SIGTERM end the
// run between frames (pipeline/interrupt.h): the frames rendered are whole, exit 130 / 143.
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands/clip_frames.h"
#include "cli/commands/commands.h"
#include "cli/commands/stereo_flags.h"
#include "cli/pipeline/interrupt.h"
#include "cli/pipeline/render_output.h"
#include "cli/pipeline/render_setup.h"
#include "cli/pipeline/stereo_stage.h"
#include "io/sequence.h"
#include "render/frame/render_frame.h"
#include "render/frame/split_screen.h"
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
  PostCut stereoAt = PostCut::Display;
  StageTranslucency translucent = StageTranslucency::Auto;
  bool quiet = false;
  bool explain = false;
  std::string lightmapCache;  // empty = the user's cache folder; "none" = no cache
  std::string grade;          // "", a look name or a .cube file
  std::optional<double> shadowDistanceM;
  bool noPost = false;        // ignore the clip's effects
  int viewports = 0;          // split screen: the first N of the clip's viewports (0 = all)
  std::optional<int> threads;
  std::string probeCache = defaultProbeCacheDir().string();  // empty: no cache
};

// Asked before frames[next]: after SIGINT / SIGTERM prints what is done (frames before `next`,
// each with all its files) and returns the exit code; 0 to go on.
int interruptedBefore(const std::vector<int>& frames, std::size_t next) {
  const int signal = interrupted();
  if (!signal) return 0;
  const std::string done = next ? formatFrames({frames.begin(), frames.begin() + std::ptrdiff_t(next)}) : "none";
  std::fflush(stdout);
  std::fprintf(stderr, "s3d: interrupted by %s after %zu of %zu frames (%s rendered, %zu not; every file written is whole)\n",
               signalName(signal).c_str(), next, frames.size(), done.c_str(), frames.size() - next);
  return interruptExitCode(signal);
}

// The frame's passes, with the stereo stage (when it ran) at its cut.
void printExplain(int frame, const RenderedFrame& rf, const StereoStage* stage, PostCut cut) {
  std::string text;
  for (std::size_t i = 0; i < kPassCount; ++i) {
    if (stage && Pass(i) == firstPassAfter(cut)) text += explainStereoStage(*stage, cut);
    text += explainPass(passName(Pass(i)), rf.passes.passes[i]);
  }
  std::printf("frame %d passes:\n%s", frame, text.c_str());
  if (rf.passes.runs(Pass::ShadowMask)) {
    const ShadowMaskStats& st = rf.center.shadowing.stats;
    std::printf("  shadow mask: %lld of %lld blocks on edges, %.1f%% of pixels re-evaluated at full resolution\n",
                st.edgeBlocks, st.blocks, 100.0 * st.reevaluatedShare());
  }
}

// A clip with viewports: the split-screen composite per frame, through the clip's post chain,
// as DIR/display.####.png; with --truth each eye of every viewport's rig (8 views for 4 players)
// composited and finished as DIR/left.####.png and DIR/right.####.png; with --stereo every
// viewport reprojected with its own rig at --stereo-at and the finished eyes as
// DIR/synth/left.####.png and DIR/synth/right.####.png.
int runSplitScreen(const RenderOptions& o, const Scene& scene, const SceneMeshes& meshes, const FrameSettings& settings,
                   const SceneLighting& lighting, const std::vector<int>& frames) {
  const std::filesystem::path dir(o.outputDir);
  AdaptationState adaptation;
  FrameSettings eyeSettings = settings;  // the true eyes hand nothing over
  eyeSettings.cut.reset();
  SplitFrame sf;
  std::array<SplitFrame, 2> eyes;
  StereoStage stage;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (const int code = interruptedBefore(frames, i)) return code;
    const int frame = frames[i];
    renderSplitFrame(sf, scene, meshes, frame, settings, adaptation, &lighting, o.viewports);
    writeDisplayFrame(dir, "display", sf.post.result.display, frame);
    double eyesMs = 0;
    if (o.frame.truth)
      for (int e = 0; e < 2; ++e) {
        SplitFrame& eye = eyes[std::size_t(e)];
        renderSplitFrame(eye, scene, meshes, frame, eyeSettings, adaptation, &lighting, o.viewports,
                         SplitEye{e ? 0.5 : -0.5, &sf.exposure});
        writeDisplayFrame(dir, e ? "right" : "left", eye.post.result.display, frame);
        eyesMs += eye.sharedMs + eye.viewportsMs + eye.postMs;
      }
    if (o.stereo) {
      runStereoStage(stage, sf, scene, settings);
      writeFinishedEyes(dir / "synth", stage, frame);
    }
    if (!o.quiet) {
      std::printf("frame %d: %zu viewports %.1f ms (shared work %.1f ms, done once), post %.1f ms", frame, sf.views.size(),
                  sf.sharedMs + sf.viewportsMs, sf.sharedMs, sf.postMs);
      if (o.stereo) std::printf(", stereo at %s %.1f ms", postCutName(o.stereoAt), stage.reprojectMs + stage.postMs);
      if (o.frame.truth) std::printf(", true eyes (%zu views) %.1f ms", 2 * sf.views.size(), eyesMs);
      std::printf("\n");
    }
    if (o.explain) {
      for (std::size_t v = 0; v < sf.views.size(); ++v) {
        const ViewTimes& t = sf.views[v].times;
        std::printf("  viewport %zu: raster %.2f ms, shadows %.2f ms (%.1f%% of pixels re-evaluated), shade %.2f ms\n", v,
                    t.rasterMs, t.shadowMs, 100.0 * sf.views[v].shadowing.stats.reevaluatedShare(), t.shadeMs);
      }
      std::printf("  composite post chain:\n");
      std::string text;
      for (Pass p = Pass::MotionBlur; p <= Pass::Mlaa; p = Pass(int(p) + 1)) {
        if (o.stereo && p == firstPassAfter(o.stereoAt)) text += explainStereoStage(stage, o.stereoAt);
        text += explainPass(passName(p), sf.postTimes[p]);
      }
      if (o.stereo && o.stereoAt == PostCut::Display) text += explainStereoStage(stage, o.stereoAt);
      std::printf("%s", text.c_str());
    }
    std::fflush(stdout);
  }
  return 0;
}

int runRender(const RenderOptions& o) {
  // SIGINT / SIGTERM from here on end the run before the next frame (the setup, with its cache
  // writes, completes first).
  const InterruptScope interruptScope;
  const auto threadLimit = limitThreads(o.threads);
  const Scene scene = loadClip(o.clip);
  const std::vector<int> frames = clipFrames(o.framesText, scene, o.clip);
  const SceneMeshes meshes = buildMeshes(scene);
  const std::filesystem::path dir(o.outputDir);
  RenderSetupOptions setupOptions;
  setupOptions.probeCache = o.probeCache;
  setupOptions.lightmapCache = o.lightmapCache;
  setupOptions.grade = o.grade;
  setupOptions.shadowDistanceM = o.shadowDistanceM;
  setupOptions.noPost = o.noPost;
  setupOptions.quiet = o.quiet;
  if (o.translucent == StageTranslucency::Layered && (!o.stereo || o.stereoAt != PostCut::Hdr))
    throw OptionError("--translucent layered needs --stereo --stereo-at hdr (the layer is reprojected before the post "
                      "chain mixes it with the rest)");
  FrameSettings base = o.frame;
  if (o.stereo) base.cut = o.stereoAt;
  const std::unique_ptr<RenderSetup> setup = prepareRender(scene, meshes, base, setupOptions);
  const FrameSettings& settings = setup->settings;
  const SceneLighting& lighting = setup->lighting;
  if (!scene.viewports.empty() || o.viewports > 1) return runSplitScreen(o, scene, meshes, settings, lighting, frames);

  AdaptationState adaptation;
  RenderedFrame rf;
  std::vector<EyeResult> synth;
  StereoStage stage;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (const int code = interruptedBefore(frames, i)) return code;
    const int frame = frames[i];
    const auto start = std::chrono::steady_clock::now();
    renderFrame(rf, scene, meshes, frame, settings, adaptation, &lighting);
    const cv::Mat centerRadiance = writeRenderedFrame(dir, rf, scene, settings);
    double stereoMs = 0;
    if (o.stereo) {
      stereoMs = writeSynthesizedEyes(dir / "synth", rf, centerRadiance, scene, synth);
      runStereoStage(stage, rf, scene, settings, o.translucent);
      writeFinishedEyes(dir / "synth", stage, frame);
    }
    if (!o.quiet) {
      const double totalMs =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      const ViewTimes& t = rf.center.times;
      std::printf("frame %d: center %.1f ms (raster %.1f, shade %.1f, store %.1f)%s, %.0f ms with writing\n",
                  frame, t.rasterMs + t.shadeMs + t.storeMs, t.rasterMs, t.shadeMs, t.storeMs,
                  o.stereo ? (", stereo " + std::to_string(int(stereoMs + 0.5)) + " ms (linear eyes), stage at " +
                              postCutName(o.stereoAt) + " " + std::to_string(int(stage.reprojectMs + stage.postMs + 0.5)) +
                              " ms")
                                 .c_str()
                           : "",
                  totalMs);
    }
    if (o.explain) printExplain(frame, rf, o.stereo ? &stage : nullptr, o.stereoAt);
    std::fflush(stdout);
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
  std::vector<std::pair<std::string, PostCut>> cuts;
  for (PostCut c : allPostCuts()) cuts.emplace_back(postCutName(c), c);
  addEnumOption(*app, "--stereo-at", o->stereoAt, cuts,
                "Where the stereo stage sits in the post chain: hdr (each eye runs the whole chain), after-motion-blur, "
                "after-bloom, before-mlaa or display (the finished center is reprojected; default, the talk's)");
  addEnumOption(*app, "--translucent", o->translucent,
                {{"auto", StageTranslucency::Auto}, {"flat", StageTranslucency::Flat}, {"layered", StageTranslucency::Layered}},
                "Translucent surfaces in the stereo stage: layered (each with its own depth; --stereo-at hdr only), flat "
                "(the blend moves with the opaque depth, the talk's); default auto: layered at hdr, else flat");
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
  f.shadows = f.staticShadows = f.lightmaps = true;
  app->add_flag("--explain", o->explain, "Print each frame's passes: why each runs or not, and its time");
  app->add_flag("--no-shadows", [&f](std::int64_t) { f.shadows = f.staticShadows = f.lightmaps = false; },
                "No shadows at all (no cascades, mask, proxy map or lightmap)");
  app->add_flag("--no-dynamic-shadows", [&f](std::int64_t) { f.shadows = false; }, "No cascades and no shadow mask");
  app->add_flag("--no-lightmap", [&f](std::int64_t) { f.lightmaps = false; }, "No baked lighting on static geometry");
  app->add_option("--lightmap-cache", o->lightmapCache,
                  "Lightmap cache folder, or 'none' (default $XDG_CACHE_HOME/s3d/lightmaps or ~/.cache/s3d/lightmaps)");
  app->add_flag("--full-res-mask", f.fullResolutionMask, "Evaluate the shadow mask at every pixel (the reference)");
  app->add_option("--shadow-distance", o->shadowDistanceM, "Far end of the shadow cascades, metres (default: the clip's, 60)")
      ->check(CLI::Range(0.5, 1e5));
  app->add_flag("--bloom", f.post.bloom, "Bloom in the display image");
  app->add_flag("--mlaa", f.post.mlaa, "Morphological anti-aliasing of the display image");
  app->add_flag("--motion-blur", f.post.motionBlur, "Per-object motion blur in the display image");
  app->add_option("--viewports", o->viewports, "Split screen: render the first N of the clip's viewports (default all)")
      ->check(CLI::Range(1, 4));
  app->add_flag("--no-post", o->noPost, "Ignore the post effects the clip's `effects` key asks for");
  app->add_option("--grade", o->grade, "Colour grading: 'warm', 'cool' or a .cube 3D LUT file");
  app->add_flag("--post", [&f, o](std::int64_t) {
    f.post.bloom = f.post.mlaa = f.post.motionBlur = true;
    if (o->grade.empty()) o->grade = "warm";
  }, "Every post effect (bloom, grade 'warm' unless --grade, MLAA, motion blur)");
  return {app, [o] { return runRender(*o); }};
}

}  // namespace s3d::cli
