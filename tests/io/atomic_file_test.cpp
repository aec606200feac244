#include "io/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "test_files.h"

namespace s3d {
namespace {

namespace fs = std::filesystem;
using test::TestDir;

std::string readText(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(AtomicFile, CreatesParentFoldersAndLeavesOnlyTheTarget) {
  TestDir dir;
  const std::string target = dir.file("a/b/out.exr");
  writeAtomically(target, [](const std::string& tmp) { writeText(tmp, "pixels"); });
  EXPECT_EQ(readText(target), "pixels");
  EXPECT_EQ(dir.entries(), std::vector<std::string>({"a"}));
  EXPECT_EQ(fs::directory_iterator(dir.path / "a/b")->path().filename(), "out.exr");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path / "a/b"), fs::directory_iterator()), 1);
}

TEST(AtomicFile, WritesAHiddenSiblingThatKeepsTheExtension) {
  TestDir dir;
  const std::string target = dir.file("frame.0001.exr");
  std::string tmpSeen;
  writeAtomically(target, [&](const std::string& tmp) {
    tmpSeen = tmp;
    EXPECT_FALSE(fs::exists(target)) << "the target must not appear before the write finished";
    writeText(tmp, "x");
  });
  const fs::path tmp(tmpSeen);
  EXPECT_EQ(tmp.parent_path(), dir.path);
  EXPECT_EQ(tmp.extension(), ".exr");
  EXPECT_EQ(tmp.filename().string().front(), '.');
  EXPECT_NE(tmp.filename().string().find("frame.0001"), std::string::npos);
  EXPECT_FALSE(fs::exists(tmp));
}

TEST(AtomicFile, RemovesTheTempFileAndRethrowsWhenWriteFails) {
  TestDir dir;
  const std::string target = dir.file("out.png");
  EXPECT_THROW(writeAtomically(target,
                               [](const std::string& tmp) {
                                 writeText(tmp, "half a file");
                                 throw std::runtime_error("disk full");
                               }),
               std::runtime_error);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(AtomicFile, KeepsTheOldFileWhenARewriteFails) {
  TestDir dir;
  const std::string target = dir.file("out.png");
  writeText(target, "old");
  EXPECT_ANY_THROW(writeAtomically(target, [](const std::string& tmp) {
    writeText(tmp, "new but broken");
    throw std::runtime_error("crash");
  }));
  EXPECT_EQ(readText(target), "old");
  EXPECT_EQ(dir.entries(), std::vector<std::string>({"out.png"}));
}

TEST(AtomicFile, ReplacesTheOldFileOnSuccess) {
  TestDir dir;
  const std::string target = dir.file("out.png");
  writeText(target, "old");
  writeAtomically(target, [](const std::string& tmp) { writeText(tmp, "new"); });
  EXPECT_EQ(readText(target), "new");
  EXPECT_EQ(dir.entries(), std::vector<std::string>({"out.png"}));
}

TEST(AtomicFile, FailsWhenWriteCreatesNoFile) {
  TestDir dir;
  EXPECT_ANY_THROW(writeAtomically(dir.file("out.png"), [](const std::string&) {}));
  EXPECT_TRUE(dir.entries().empty());
}

TEST(AtomicFile, GivesConcurrentWritersDistinctTempNames) {
  TestDir dir;
  std::mutex mutex;
  std::set<std::string> temps;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < 50; ++i)
        writeAtomically(dir.file("same.exr"), [&](const std::string& tmp) {
          writeText(tmp, std::to_string(t));
          std::lock_guard<std::mutex> lock(mutex);
          temps.insert(tmp);
        });
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(temps.size(), 200u);
  EXPECT_EQ(dir.entries(), std::vector<std::string>({"same.exr"}));
}

}  // namespace
}  // namespace s3d
