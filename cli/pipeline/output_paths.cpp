#include "cli/pipeline/output_paths.h"

#include <cassert>
#include <cstdint>
#include <filesystem>
#include <unordered_map>
#include <unordered_set>

namespace s3d::cli {
namespace {

namespace fs = std::filesystem;

// A folder as the check sees it: resolved, and the names in it that are symbolic links
// (read once from the folder's listing, usually none), so that a file costs no system call.
struct Folder {
  std::string resolved;
  std::unordered_set<std::string> links;
};

// The folders of a check, by the folder as given: the files of a sequence share a few.
using FolderCache = std::unordered_map<std::string, Folder>;

fs::path weaklyCanonical(const fs::path& p) {
  std::error_code ec;
  fs::path out = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : out;  // unreadable folders: as written
}

const Folder& folderOf(FolderCache& folders, const std::string& given) {
  auto it = folders.find(given);
  if (it != folders.end()) return it->second;
  Folder f;
  f.resolved = weaklyCanonical(given.empty() ? fs::path(".") : fs::path(given)).string();
  std::error_code ec;  // a folder that does not exist (yet) holds no link
  for (fs::directory_iterator entry(f.resolved, ec), end; !ec && entry != end; entry.increment(ec))
    if (entry->is_symlink(ec)) f.links.insert(entry->path().filename().string());
  return folders.emplace(given, std::move(f)).first->second;
}

std::string resolveWith(FolderCache& folders, const std::string& path) {
  const size_t slash = path.rfind('/');
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (name.empty() || name == "." || name == "..") return weaklyCanonical(path).string();
  const Folder& folder = folderOf(folders, slash == std::string::npos ? "" : slash == 0 ? "/" : path.substr(0, slash));
  std::string full = folder.resolved;
  if (full.empty() || full.back() != '/') full += '/';
  full += name;
  return folder.links.count(name) ? weaklyCanonical(full).string() : full;  // a link is its target
}

// A file seen by the check: the hash of its resolved path, whether it is an input or an
// output, and where it is listed (its frame's index in RunFiles::frames, -1 for a file of the
// whole run, and its place in that list): 16 bytes a file instead of its name.
struct Seen {
  enum Kind : uint8_t { Empty, Input, Output };
  uint64_t hash = 0;
  int32_t frameIndex = -1;
  uint16_t index = 0;
  Kind kind = Empty;
};

// The files seen so far, by hash: open addressing with linear probing in a power-of-two table
// kept at most half full, so a file costs one probe and no allocation. Files with one hash
// lie along one probe chain in the order they were added.
struct SeenTable {
  std::vector<Seen> slots;
  size_t count = 0;
};

void place(SeenTable& t, const Seen& s) {
  const size_t mask = t.slots.size() - 1;
  size_t i = s.hash & mask;
  while (t.slots[i].kind != Seen::Empty) i = (i + 1) & mask;
  t.slots[i] = s;
}

// Makes room for `files` files in all without growing again.
void reserve(SeenTable& t, size_t files) {
  size_t size = 16;
  while (size < 2 * files) size *= 2;
  if (size <= t.slots.size()) return;
  std::vector<Seen> old(size);
  old.swap(t.slots);
  for (const Seen& s : old)
    if (s.kind != Seen::Empty) place(t, s);
}

void add(SeenTable& t, const Seen& s) {
  reserve(t, t.count + 1);  // doubles the table when it would pass half full
  place(t, s);
  ++t.count;
}

std::string outputRole(const RunFile& f) {
  return f.frame ? "frame " + std::to_string(*f.frame) + ", " + f.what : f.what;
}

std::string inputRole(const RunFile& f) {
  return f.frame ? f.what + ", frame " + std::to_string(*f.frame) : f.what;
}

// Where two names differ on the page, the message says what both resolve to.
std::string bothAre(const RunFile& a, const RunFile& b, const std::string& resolved) {
  return a.path == b.path ? "" : "; both are '" + resolved + "'";
}

struct Check {
  const RunFiles& files;
  FolderCache folders;
  SeenTable seen;

  std::string resolve(const std::string& path) { return resolveWith(folders, path); }

  // The file a slot names, listed again (only when a hash matches: the error path).
  RunFile fileOf(const Seen& s) const {
    const bool input = s.kind == Seen::Input;
    if (s.frameIndex < 0) return (input ? files.inputs : files.outputs)[s.index];
    const int frame = files.frames[static_cast<size_t>(s.frameIndex)];
    return (input ? files.frameInputs : files.frameOutputs)(frame)[s.index];
  }

  void addInput(const RunFile& f, int32_t frameIndex, size_t index) {
    assert(index <= UINT16_MAX);  // a list holds a few files
    add(seen, {std::hash<std::string>{}(resolve(f.path)), frameIndex, static_cast<uint16_t>(index), Seen::Input});
  }

  // Throws when an input or an earlier output resolves to the output's path (a hash match is
  // confirmed on the names, so two paths that merely share a hash never collide).
  void addOutput(const RunFile& f, int32_t frameIndex, size_t index) {
    assert(index <= UINT16_MAX);
    const std::string resolved = resolve(f.path);
    const uint64_t hash = std::hash<std::string>{}(resolved);
    const size_t mask = seen.slots.size() - 1;
    for (size_t i = hash & mask; seen.slots[i].kind != Seen::Empty; i = (i + 1) & mask) {
      const Seen& s = seen.slots[i];
      if (s.hash != hash) continue;
      const RunFile other = fileOf(s);
      if (resolve(other.path) != resolved) continue;
      if (s.kind == Seen::Input)
        throw OptionError("the output '" + f.path + "' (" + outputRole(f) + ") is the input '" + other.path + "' (" +
                          inputRole(other) + bothAre(f, other, resolved) + "): it would be overwritten");
      throw OptionError("the outputs '" + other.path + "' (" + outputRole(other) + ") and '" + f.path + "' (" +
                        outputRole(f) + bothAre(f, other, resolved) + ") are one file: one would overwrite the other");
    }
    add(seen, {hash, frameIndex, static_cast<uint16_t>(index), Seen::Output});
  }
};

// The number of files a run lists: those of the whole run and a frame's count times the frames.
size_t fileCount(const std::vector<RunFile>& once, const FrameFiles& perFrame, const std::vector<int>& frames) {
  return once.size() + (perFrame && !frames.empty() ? perFrame(frames.front()).size() * frames.size() : 0);
}

}  // namespace

std::string resolvedPath(const std::string& path) {
  FolderCache folders;
  return resolveWith(folders, path);
}

void checkRunFiles(const RunFiles& files) {
  Check check{files, {}, {}};
  reserve(check.seen, fileCount(files.inputs, files.frameInputs, files.frames) +
                          fileCount(files.outputs, files.frameOutputs, files.frames));
  for (size_t i = 0; i < files.inputs.size(); ++i) check.addInput(files.inputs[i], -1, i);
  if (files.frameInputs)
    for (size_t k = 0; k < files.frames.size(); ++k) {
      const std::vector<RunFile> list = files.frameInputs(files.frames[k]);
      for (size_t i = 0; i < list.size(); ++i) check.addInput(list[i], static_cast<int32_t>(k), i);
    }
  for (size_t i = 0; i < files.outputs.size(); ++i) check.addOutput(files.outputs[i], -1, i);
  if (files.frameOutputs)
    for (size_t k = 0; k < files.frames.size(); ++k) {
      const std::vector<RunFile> list = files.frameOutputs(files.frames[k]);
      for (size_t i = 0; i < list.size(); ++i) check.addOutput(list[i], static_cast<int32_t>(k), i);
    }
}

std::vector<RunFile> stereoRunInputs(const StereoOptions& opts, const FramePlan& plan) {
  std::vector<RunFile> files;
  if (!plan.video) return files;
  files.push_back({opts.colorPath, "--color", std::nullopt});
  if (!opts.depthPath.empty()) files.push_back({opts.depthPath, "--depth", std::nullopt});
  return files;
}

std::vector<RunFile> stereoFrameInputs(const StereoOptions& opts, const FramePlan& plan, int frame) {
  std::vector<RunFile> files;
  if (plan.video) return files;
  const FrameSource src = frameSource(opts, plan, frame);
  const std::optional<int> number = plan.sequence ? std::optional<int>(frame) : std::nullopt;
  files.push_back({src.colorPath, "--color", number});
  if (!src.depthPath.empty()) files.push_back({src.depthPath, "--depth", number});
  return files;
}

}  // namespace s3d::cli
