// --resume after `kill -9`: a run killed in the middle leaves only whole outputs (atomic
// writes: hidden temporaries are never taken for outputs), and the resumed run's files
// equal an uninterrupted run's byte for byte.
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <thread>

#include "batch_test_support.h"

namespace s3d::test {
namespace {

class ResumeAfterKill : public CliTest {};

// Outputs named like results (left/right.NNNN.exr); temporaries are hidden (".left.tmp-...").
size_t resultsIn(const fs::path& dir) {
  size_t n = 0;
  for (const std::string& f : filesBelow(dir)) n += f[0] != '.' ? 1 : 0;
  return n;
}

TEST_F(ResumeAfterKill, ResumedRunEqualsAnUninterruptedOne) {
  constexpr int kFrames = 40;
  writeSequence(dir_ / "in", 1, kFrames, 480, 270);
  const std::string args = "convert --color " + q(seqPattern(dir_ / "in")) + kRigFlags +
                           " --frames 1-40 --threads 2 --quiet -o ";
  const fs::path killed = dir_ / "killed", clean = dir_ / "clean";

  const pid_t pid = startS3d(args + q(killed / "%V.####.exr"));
  ASSERT_GT(pid, 0);
  // Kill once some frames are out, well before the end.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (resultsIn(killed) < 10 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before it was killed";
  const size_t before = resultsIn(killed);
  ASSERT_LT(before, 2u * kFrames) << "killed too late to test anything";
  int complete = 0;  // frames with both eyes written
  for (int n = 1; n <= kFrames; ++n) {
    char l[32], r[32];
    std::snprintf(l, sizeof l, "left.%04d.exr", n);
    std::snprintf(r, sizeof r, "right.%04d.exr", n);
    complete += fs::exists(killed / l) && fs::exists(killed / r) ? 1 : 0;
  }

  // Every output there is a whole file (it reads), whatever was in flight.
  for (const std::string& f : filesBelow(killed)) {
    if (f[0] == '.') continue;
    EXPECT_NO_THROW(readImage((killed / f).string(), 0)) << f;
  }

  const RunResult resumed =
      runS3d(args + q(killed / "%V.####.exr") + " --resume --summary " + q(dir_ / "s.json"));
  ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
  const auto s = readJsonFile(dir_ / "s.json");
  EXPECT_EQ(s["frames"]["skipped"].get<int>(), complete) << s.dump();
  EXPECT_EQ(s["frames"]["skipped"].get<int>() + s["frames"]["done"].get<int>(), kFrames);

  const RunResult full = runS3d(args + q(clean / "%V.####.exr"));
  ASSERT_EQ(full.exitCode, 0) << full.err;
  // The killed run's hidden temporaries are gone too: the folders are equal as they stand.
  expectSameFolders(clean, killed);
}

}  // namespace
}  // namespace s3d::test
