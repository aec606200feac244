// SIGINT and SIGTERM during a run that writes frames: the run reads no new frame, finishes the
// frames in flight, leaves no temporary (nor an unfinished video), writes its summary saying so,
// exits 130 / 143, and --resume then gives what one uninterrupted run gives, byte for byte.
// The handler and the pipeline's reaction are tested in-process; the commands by signalling
// the built s3d once its first frame is out.
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "batch_test_support.h"
#include "cli/pipeline/interrupt.h"
#include "cli/pipeline/pipeline.h"
#include "diffuse_clip.h"
#include "io/sequence.h"

namespace s3d::test {
namespace {

using cli::InterruptScope;
using cli::interrupted;

// Sets a signal's disposition for the test and puts the old one back after.
class Disposition {
 public:
  Disposition(int signal, void (*handler)(int)) : signal_(signal) {
    struct sigaction action {};
    action.sa_handler = handler;
    sigemptyset(&action.sa_mask);
    sigaction(signal, &action, &previous_);
  }
  ~Disposition() { sigaction(signal_, &previous_, nullptr); }
  Disposition(const Disposition&) = delete;
  Disposition& operator=(const Disposition&) = delete;

 private:
  int signal_;
  struct sigaction previous_ {};
};

// A handler that is neither the default nor ignoring, to tell a restored disposition apart.
void testHandler(int) {}

void (*handlerOf(int signal))(int) {
  struct sigaction now {};
  sigaction(signal, nullptr, &now);
  return now.sa_handler;
}

TEST(InterruptScope, KeepsTheFirstSignalAndRestoresTheHandlersAfter) {
  const Disposition term(SIGTERM, testHandler), sigint(SIGINT, testHandler);
  {
    const InterruptScope scope;
    EXPECT_EQ(interrupted(), 0);
    EXPECT_NE(handlerOf(SIGTERM), testHandler);
    ASSERT_EQ(::raise(SIGTERM), 0);
    ASSERT_EQ(::raise(SIGINT), 0);
    EXPECT_EQ(interrupted(), SIGTERM) << "a later signal does not replace the first";
  }
  EXPECT_EQ(handlerOf(SIGTERM), testHandler);
  EXPECT_EQ(handlerOf(SIGINT), testHandler);
  const InterruptScope next;
  EXPECT_EQ(interrupted(), 0) << "a new scope starts uninterrupted";
  EXPECT_EQ(cli::interruptExitCode(SIGINT), 130);
  EXPECT_EQ(cli::interruptExitCode(SIGTERM), 143);
}

TEST(InterruptScope, LeavesAnIgnoredSignalIgnored) {
  const Disposition sigint(SIGINT, SIG_IGN), term(SIGTERM, testHandler);
  const InterruptScope scope;
  EXPECT_EQ(handlerOf(SIGINT), SIG_IGN);
  ASSERT_EQ(::raise(SIGINT), 0);
  EXPECT_EQ(interrupted(), 0);
}

// A pipeline over frames 1..20 whose read stage raises the interruption flag after reading
// frame `at`; returns the frames read and written.
struct PipelineRun {
  std::vector<int> read, written;
  cli::PipelineResult result;
};
PipelineRun runInterruptedAt(int at) {
  std::vector<int> frames(20);
  for (int i = 0; i < 20; ++i) frames[size_t(i)] = i + 1;
  PipelineRun run;
  int flag = 0;
  cli::PipelineStages stages;
  stages.read = [&](int frame, cli::ConvertedFrame& f) {
    f.frame = frame;
    run.read.push_back(frame);
    if (frame == at) flag = SIGTERM;
    return true;
  };
  stages.convert = [](cli::ConvertedFrame&) { std::this_thread::sleep_for(std::chrono::milliseconds(1)); };
  stages.write = [&](cli::ConvertedFrame& f) { run.written.push_back(f.frame); };
  cli::PipelineOptions options;
  options.maxInFlight = 4;
  options.interrupted = [&] { return flag; };
  run.result = cli::runPipeline(frames, stages, options, [](const cli::ConvertedFrame&, const cli::FrameFailure*) {});
  return run;
}

TEST(PipelineInterrupt, EndsTheInputAndFinishesTheFramesInFlight) {
  const PipelineRun run = runInterruptedAt(5);
  const std::vector<int> firstFive = {1, 2, 3, 4, 5};
  EXPECT_EQ(run.read, firstFive) << "no frame is read after the signal";
  EXPECT_EQ(run.written, firstFive) << "every frame read is written";
  EXPECT_EQ(run.result.done, 5u);
  EXPECT_EQ(run.result.doneFrames, firstFive);
  EXPECT_EQ(run.result.notRun, 15u);
  EXPECT_EQ(run.result.interruptedBy, SIGTERM);
}

TEST(PipelineInterrupt, ASignalAfterTheLastFrameIsReadDoesNotCutTheRunShort) {
  const PipelineRun run = runInterruptedAt(20);
  EXPECT_EQ(run.result.done, 20u);
  EXPECT_EQ(run.result.notRun, 0u);
  EXPECT_EQ(run.result.interruptedBy, 0);
}

// ---- the commands ----

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Hidden files below dir: io's temporaries (".left.0004.tmp-<pid>-<n>.exr").
std::vector<std::string> hiddenFiles(const fs::path& dir) {
  std::vector<std::string> hidden;
  for (const std::string& f : filesBelow(dir))
    if (fs::path(f).filename().string()[0] == '.') hidden.push_back(f);
  return hidden;
}

// Starts `s3d args` with its output in `log`, waits until the log holds `ready` (the first
// frame is out), sends `signal` and returns the exit status; nullopt (with a failure) when the
// run ended before it could be signalled or never got ready.
std::optional<int> signalOnceReady(const std::string& args, const fs::path& log, const std::string& ready, int signal) {
  const pid_t pid = startS3d(args, log);
  EXPECT_GT(pid, 0);
  if (pid <= 0) return std::nullopt;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  while (slurp(log).find(ready) == std::string::npos) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ADD_FAILURE() << "the run ended before it printed '" << ready << "': " << slurp(log);
      return std::nullopt;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      ADD_FAILURE() << "no '" << ready << "' within 120 s: " << slurp(log);
      return std::nullopt;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_EQ(::kill(pid, signal), 0);
  EXPECT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status)) << "killed by the signal instead of ending: " << slurp(log);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class Interrupt : public CliTest {
 protected:
  static constexpr int kFrames = 48;

  // kFrames input frames: 5 distinct ones (writeSequence), the rest hard links to them, so a
  // long run costs little disk.
  void writeInput() {
    writeSequence(dir_ / "in", 1, 5, 480, 270);
    for (int n = 6; n <= kFrames; ++n) {
      char from[32], to[32];
      std::snprintf(from, sizeof from, "seq.%04d.exr", (n - 1) % 5 + 1);
      std::snprintf(to, sizeof to, "seq.%04d.exr", n);
      fs::create_hard_link(dir_ / "in" / from, dir_ / "in" / to);
    }
  }
  std::string convertArgs() const {
    return "convert --color " + q(seqPattern(dir_ / "in")) + kRigFlags + " --frames 1-" + std::to_string(kFrames) +
           " --threads 2 --max-in-flight 3 ";
  }

  // Signals a conversion once its first frame is written, checks what the interrupted run
  // left, resumes it and compares with an uninterrupted run.
  void interruptResumeAndCompare(int signal, const char* name, int exitCode) {
    writeInput();
    const fs::path out = dir_ / "out", clean = dir_ / "clean", log = dir_ / "run.log";
    const std::string args = convertArgs() + "-o " + q(out / "%V.####.exr");
    const std::optional<int> code =
        signalOnceReady(args + " --summary " + q(dir_ / "s.json"), log, "(1/" + std::to_string(kFrames) + ")", signal);
    ASSERT_TRUE(code.has_value());
    EXPECT_EQ(*code, exitCode) << slurp(log);
    EXPECT_EQ(hiddenFiles(out), std::vector<std::string>{}) << "no temporary is left";

    const auto s = readJsonFile(dir_ / "s.json");
    EXPECT_EQ(s["interrupted"], true) << s.dump();
    EXPECT_EQ(s["signal"], name);
    EXPECT_EQ(s["exit_code"], exitCode);
    const std::vector<int> done = parseFrames(s["done_frames"].get<std::string>());
    ASSERT_GE(done.size(), 1u);
    ASSERT_LT(done.size(), size_t(kFrames)) << "signalled too late to test anything";
    EXPECT_EQ(s["frames"]["done"].get<size_t>(), done.size());
    EXPECT_EQ(s["frames"]["done"].get<int>() + s["frames"]["not_run"].get<int>(), kFrames) << s.dump();
    // The frames in flight were finished: each done frame has both eyes, no other frame has any.
    EXPECT_EQ(filesBelow(out), eyeFileNames(done, "exr"));
    const std::string text = slurp(log);
    EXPECT_NE(text.find("s3d: interrupted by " + std::string(name) + " after " + std::to_string(done.size()) + " of " +
                        std::to_string(kFrames) + " frames"),
              std::string::npos)
        << text;

    const RunResult resumed = runS3d(args + " --resume --quiet --summary " + q(dir_ / "resumed.json"));
    ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
    const auto r = readJsonFile(dir_ / "resumed.json");
    EXPECT_EQ(r["frames"]["skipped"].get<size_t>(), done.size());
    EXPECT_EQ(r["interrupted"], false);
    const RunResult full = runS3d(convertArgs() + "--quiet -o " + q(clean / "%V.####.exr"));
    ASSERT_EQ(full.exitCode, 0) << full.err;
    expectSameFolders(clean, out);
  }
};

TEST_F(Interrupt, SigtermFinishesFramesInFlightAndExits143) { interruptResumeAndCompare(SIGTERM, "SIGTERM", 143); }

TEST_F(Interrupt, SigintFinishesFramesInFlightAndExits130) { interruptResumeAndCompare(SIGINT, "SIGINT", 130); }

TEST_F(Interrupt, InterruptedVideoLeavesNoFile) {
  writeInput();
  const fs::path out = dir_ / "out";
  const std::optional<int> code =
      signalOnceReady(convertArgs() + "--layout sbs -o " + q(out / "pair.mkv") + " --summary " + q(dir_ / "s.json"),
                      dir_ / "run.log", "(1/" + std::to_string(kFrames) + ")", SIGTERM);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 143) << slurp(dir_ / "run.log");
  EXPECT_EQ(filesBelow(out), std::vector<std::string>{}) << "neither the video nor its temporary";
  const auto s = readJsonFile(dir_ / "s.json");
  EXPECT_EQ(s["interrupted"], true) << s.dump();
  EXPECT_LT(s["frames"]["done"].get<int>(), kFrames) << "signalled too late to test anything";
}

TEST_F(Interrupt, InterruptedRenderLeavesWholeFramesAndNoTemporary) {
  constexpr int kRenderFrames = 200;
  std::string clip = kDiffuseClip;
  clip.replace(clip.find("\"last\": 0"), 9, "\"last\": " + std::to_string(kRenderFrames - 1));
  std::ofstream(dir_ / "clip.json") << clip;
  const fs::path out = dir_ / "out";
  const std::optional<int> code =
      signalOnceReady("render " + q(dir_ / "clip.json") + " -o " + q(out) + " --width 96 --height 54 --threads 2" +
                          " --no-probe-cache --lightmap-cache " + q(dir_ / "cache"),
                      dir_ / "run.log", "frame 0:", SIGTERM);
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 143) << slurp(dir_ / "run.log");
  EXPECT_EQ(hiddenFiles(out), std::vector<std::string>{}) << "no temporary is left";
  // Every frame begun is whole: its center EXR and display PNG both there and readable.
  std::set<std::string> centers, displays;
  for (const std::string& f : filesBelow(out)) {
    const std::string stem = fs::path(f).stem().string();  // center.0003
    const std::string frame = stem.substr(stem.find('.') + 1);
    (f.starts_with("center.") ? centers : displays).insert(frame);
    EXPECT_NO_THROW(readImage((out / f).string(), 0)) << f;
  }
  EXPECT_EQ(centers, displays);
  EXPECT_GE(centers.size(), 1u);
  EXPECT_LT(centers.size(), size_t(kRenderFrames)) << "signalled too late to test anything";
  EXPECT_NE(slurp(dir_ / "run.log").find("s3d: interrupted by SIGTERM after " + std::to_string(centers.size()) + " of " +
                                         std::to_string(kRenderFrames) + " frames"),
            std::string::npos)
      << slurp(dir_ / "run.log");
}

}  // namespace
}  // namespace s3d::test
