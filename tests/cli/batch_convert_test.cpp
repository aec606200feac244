// End-to-end tests of `s3d convert` as a batch pipeline: output independent of threads and
// frames in flight, frame steps, farm chunks, --resume, --keep-going, progress and the run
// summary. Inputs are small sequences written in the test.
#include <thread>

#include "batch_test_support.h"

namespace s3d::test {
namespace {

class BatchConvert : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    writeSequence(dir_ / "in", 1, 6);
  }
  // convert of the test sequence with `args`; returns the run.
  RunResult convert(const std::string& frames, const fs::path& out, const std::string& args = "") {
    return runS3d("convert --color " + q(seqPattern(dir_ / "in")) + kRigFlags + " --frames " +
                  frames + " -o " + q(out / "%V.####.exr") + " " + args);
  }
  static std::vector<std::string> eyesOf(const std::vector<int>& frames) {
    return eyeFileNames(frames, "exr");
  }
};

TEST_F(BatchConvert, OutputDoesNotDependOnThreadsOrFramesInFlight) {
  const fs::path ref = dir_ / "ref";
  ASSERT_EQ(convert("1-6", ref, "--threads 1 --max-in-flight 1").exitCode, 0);
  for (const char* args : {"--threads 1 --max-in-flight 3", "--threads 2 --max-in-flight 1",
                           "--threads 2 --max-in-flight 2", "--threads 2 --max-in-flight 6",
                           "--threads 2"}) {
    const fs::path out = dir_ / "runs" / std::to_string(std::hash<std::string>{}(args));
    const RunResult r = convert("1-6", out, args);
    ASSERT_EQ(r.exitCode, 0) << args << ": " << r.err;
    SCOPED_TRACE(args);
    expectSameFolders(ref, out);
  }
}

// The pipeline's frame equals the same file converted on its own (the one-frame path).
TEST_F(BatchConvert, SequenceFrameEqualsTheSingleFileConversion) {
  ASSERT_EQ(convert("1-6", dir_ / "seq").exitCode, 0);
  const RunResult r = runS3d("convert --color " + q(dir_ / "in" / "seq.0004.exr") + kRigFlags +
                             " -o " + q(dir_ / "one" / "%V.0004.exr"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto seq = folderBytes(dir_ / "seq"), one = folderBytes(dir_ / "one");
  ASSERT_EQ(one.size(), 2u);
  for (const auto& [name, bytes] : one) EXPECT_TRUE(seq.at(name) == bytes) << name;
}

// Files carry no write time stamp (OIIO's DateTime / EXR capDate): two runs a second apart
// write the same bytes, in EXR and TIFF.
TEST_F(BatchConvert, RunsAtDifferentTimesWriteIdenticalBytes) {
  for (const char* run : {"a", "b"}) {
    ASSERT_EQ(convert("1-2", dir_ / run).exitCode, 0);
    const RunResult r = runS3d("convert --color " + q(dir_ / "in" / "seq.0001.exr") + kRigFlags +
                               " --layout sbs -o " + q(dir_ / run / "sbs.tif"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  }
  expectSameFolders(dir_ / "a", dir_ / "b");
}

TEST_F(BatchConvert, FrameStepsConvertEveryOtherFrame) {
  ASSERT_EQ(convert("1-6x2", dir_ / "out").exitCode, 0);
  EXPECT_EQ(filesBelow(dir_ / "out"), eyesOf({1, 3, 5}));
}

TEST_F(BatchConvert, ChunkCombinesWithFramesAsAContiguousShare) {
  // Frames 1, 3, 5 (of 1-6x2) in two chunks: 1/2 gets {1}, 2/2 gets {3, 5}.
  ASSERT_EQ(convert("1-6x2", dir_ / "c1", "--chunk 1/2").exitCode, 0);
  ASSERT_EQ(convert("1-6x2", dir_ / "c2", "--chunk 2/2").exitCode, 0);
  EXPECT_EQ(filesBelow(dir_ / "c1"), eyesOf({1}));
  EXPECT_EQ(filesBelow(dir_ / "c2"), eyesOf({3, 5}));
}

TEST_F(BatchConvert, UnionOfChunkedRunsEqualsOneRun) {
  ASSERT_EQ(convert("1-6", dir_ / "single").exitCode, 0);
  for (const char* chunk : {"1/4", "2/4", "3/4", "4/4"}) {
    const RunResult r = convert("1-6", dir_ / "farm", std::string("--chunk ") + chunk);
    ASSERT_EQ(r.exitCode, 0) << chunk << ": " << r.err;
  }
  expectSameFolders(dir_ / "single", dir_ / "farm");
}

TEST_F(BatchConvert, BadChunkIsRejected) {
  for (const char* chunk : {"0/3", "4/3", "2", "a/b", "1/0"}) {
    const RunResult r = convert("1-6", dir_ / "out", std::string("--chunk ") + chunk);
    EXPECT_NE(r.exitCode, 0) << chunk;
    EXPECT_NE(r.err.find("--chunk"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(filesBelow(dir_ / "out").empty());
}

TEST_F(BatchConvert, ResumeSkipsCompleteFramesAndRedoesIncompleteOnes) {
  ASSERT_EQ(convert("1-6", dir_ / "ref").exitCode, 0);
  ASSERT_EQ(convert("1-4", dir_ / "out").exitCode, 0);
  fs::remove(dir_ / "out" / "right.0002.exr");  // frame 2 is incomplete now
  const RunResult r = convert("1-6", dir_ / "out", "--resume --summary " + q(dir_ / "s.json"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto s = readJsonFile(dir_ / "s.json");
  EXPECT_EQ(s["frames"]["skipped"], 3) << s.dump();  // 1, 3, 4
  EXPECT_EQ(s["frames"]["done"], 3) << s.dump();     // 2, 5, 6
  expectSameFolders(dir_ / "ref", dir_ / "out");
}

TEST_F(BatchConvert, ResumeCountsDiagnosticsAsPartOfTheFrame) {
  const std::string diag = " --diagnostics " + q(dir_ / "diag");
  ASSERT_EQ(convert("1-3", dir_ / "out", diag).exitCode, 0);
  fs::remove(dir_ / "diag" / "left.window.0003.png");
  const RunResult r = convert("1-3", dir_ / "out", "--resume --summary " + q(dir_ / "s.json") + diag);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(readJsonFile(dir_ / "s.json")["frames"]["done"], 1);
  EXPECT_TRUE(fs::exists(dir_ / "diag" / "left.window.0003.png"));
}

TEST_F(BatchConvert, KeepGoingReportsACorruptFrameAndConvertsTheOthers) {
  const fs::path bad = dir_ / "in" / "seq.0003.exr";
  fs::resize_file(bad, fs::file_size(bad) / 2);
  const RunResult r = convert("1-6", dir_ / "out", "--keep-going --summary " + q(dir_ / "s.json"));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_EQ(filesBelow(dir_ / "out"), eyesOf({1, 2, 4, 5, 6}));
  EXPECT_NE(r.err.find(bad.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("frame 3"), std::string::npos) << r.err;
  const auto s = readJsonFile(dir_ / "s.json");
  EXPECT_EQ(s["frames"]["done"], 5);
  ASSERT_EQ(s["failures"].size(), 1u) << s.dump();
  EXPECT_EQ(s["failures"][0]["frame"], 3);
  EXPECT_EQ(s["failures"][0]["file"], bad.string());
  EXPECT_NE(s["failures"][0]["message"].get<std::string>().find(bad.string()), std::string::npos);
  EXPECT_EQ(s["exit_code"], 2);
}

TEST_F(BatchConvert, WithoutKeepGoingACorruptFrameStopsTheRun) {
  const fs::path bad = dir_ / "in" / "seq.0003.exr";
  fs::resize_file(bad, fs::file_size(bad) / 2);
  for (const char* inFlight : {"1", "6"}) {
    const fs::path out = dir_ / (std::string("out") + inFlight);
    const RunResult r = convert("1-6", out, std::string("--max-in-flight ") + inFlight +
                                                " --summary " + q(dir_ / "s.json"));
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.err.find("s3d: error: frame 3: " + bad.string()), std::string::npos) << r.err;
    // Frames before the bad one are complete, none after it is written, no temporary is left.
    EXPECT_EQ(filesBelow(out), eyesOf({1, 2})) << "max in flight " << inFlight;
    const auto s = readJsonFile(dir_ / "s.json");
    EXPECT_EQ(s["exit_code"], 1);
    EXPECT_EQ(s["frames"]["done"], 2);
    EXPECT_EQ(s["frames"]["not_run"], 3);
  }
}

TEST_F(BatchConvert, ProgressIsPlainLinesWithoutATerminal) {
  const RunResult r = convert("1-6", dir_ / "out", "--progress-every 2");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no bar redraws in a log";
  for (const char* line : {"frame 2 (2/6)", "frame 4 (4/6)", "frame 6 (6/6)"})
    EXPECT_NE(r.err.find(line), std::string::npos) << line << " in: " << r.err;
  EXPECT_EQ(r.err.find("frame 1 (1/6)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("6 of 6 frames done"), std::string::npos) << "the human summary: " << r.err;
}

TEST_F(BatchConvert, QuietPrintsNothing) {
  const RunResult r = convert("1-6", dir_ / "out", "--quiet");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
}

TEST_F(BatchConvert, SummaryJsonHoldsCountsStagesAndPeakMemory) {
  const RunResult r = convert("1-6", dir_ / "out", "--chunk 1/2 --max-in-flight 2 --summary " +
                                                       q(dir_ / "s.json"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto s = readJsonFile(dir_ / "s.json");
  for (const char* key : {"frames", "failures", "wall_s", "fps", "stages_ms", "peak_rss_bytes",
                          "peak_rss_mb", "max_in_flight", "threads", "chunk", "exit_code"})
    EXPECT_TRUE(s.contains(key)) << key << " in " << s.dump();
  for (const char* key : {"selected", "done", "skipped", "failed", "not_run"})
    EXPECT_TRUE(s["frames"].contains(key)) << key;
  for (const char* stage : {"read", "convert", "write"}) {
    EXPECT_GT(s["stages_ms"][stage]["total"].get<double>(), 0) << stage;
    EXPECT_GT(s["stages_ms"][stage]["per_frame"].get<double>(), 0) << stage;
  }
  EXPECT_EQ(s["frames"]["selected"], 3);
  EXPECT_EQ(s["frames"]["done"], 3);
  EXPECT_EQ(s["max_in_flight"], 2);
  EXPECT_EQ(s["chunk"], "1/2");
  EXPECT_GT(s["peak_rss_bytes"].get<long long>(), 1 << 20);
}

}  // namespace
}  // namespace s3d::test
