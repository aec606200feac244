#include "cli/pipeline/output_paths.h"

#include <cstdint>
#include <filesystem>
#include <unordered_map>

namespace s3d::cli {
namespace {

namespace fs = std::filesystem;

// The resolved folders of a check, by the folder as given: the files of a sequence share a
// few folders, so each file costs one symlink_status (is the file itself a link?) and no
// walk of its folders.
using FolderCache = std::unordered_map<std::string, std::string>;

fs::path weaklyCanonical(const fs::path& p) {
  std::error_code ec;
  fs::path out = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return ec ? fs::absolute(p).lexically_normal() : out;  // unreadable folders: as written
}

std::string resolveWith(FolderCache& folders, const std::string& path) {
  const fs::path p(path);
  const fs::path name = p.filename();
  if (name.empty() || name == "." || name == "..") return weaklyCanonical(p).string();
  const std::string parent = p.parent_path().string();
  auto it = folders.find(parent);
  if (it == folders.end())
    it = folders.emplace(parent, weaklyCanonical(parent.empty() ? fs::path(".") : fs::path(parent)).string()).first;
  fs::path full = fs::path(it->second) / name;
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(full, ec))) full = weaklyCanonical(full);  // a link is its target
  return full.string();
}

// Where a listed file is: its frame's index in RunFiles::frames (-1: a file of the whole run)
// and its place in that list. Eight bytes per file instead of its name.
struct FileRef {
  int32_t frameIndex = -1;
  uint32_t index = 0;
};
using FileIndex = std::unordered_multimap<size_t, FileRef>;  // by the hash of the resolved path

struct Check {
  const RunFiles& files;
  FolderCache folders;
  FileIndex inputs, outputs;

  std::string resolve(const std::string& path) { return resolveWith(folders, path); }

  // The file a reference names, listed again (only when a hash matches: the error path).
  RunFile fileAt(FileRef r, bool input) const {
    if (r.frameIndex < 0) return (input ? files.inputs : files.outputs)[r.index];
    const int frame = files.frames[static_cast<size_t>(r.frameIndex)];
    return (input ? files.frameInputs : files.frameOutputs)(frame)[r.index];
  }

  // The file in `index` whose resolved path is `resolved`, if any (a hash match is confirmed
  // on the names, so two paths that merely share a hash never collide).
  std::optional<RunFile> find(const FileIndex& index, bool input, size_t hash, const std::string& resolved) {
    auto [it, end] = index.equal_range(hash);
    for (; it != end; ++it) {
      RunFile f = fileAt(it->second, input);
      if (resolve(f.path) == resolved) return f;
    }
    return std::nullopt;
  }

  void addInput(const RunFile& f, FileRef ref) { inputs.emplace(std::hash<std::string>{}(resolve(f.path)), ref); }

  void addOutput(const RunFile& f, FileRef ref);
};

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

void Check::addOutput(const RunFile& f, FileRef ref) {
  const std::string resolved = resolve(f.path);
  const size_t hash = std::hash<std::string>{}(resolved);
  if (const auto in = find(inputs, true, hash, resolved))
    throw OptionError("the output '" + f.path + "' (" + outputRole(f) + ") is the input '" + in->path + "' (" +
                      inputRole(*in) + bothAre(f, *in, resolved) + "): it would be overwritten");
  if (const auto out = find(outputs, false, hash, resolved))
    throw OptionError("the outputs '" + out->path + "' (" + outputRole(*out) + ") and '" + f.path + "' (" +
                      outputRole(f) + bothAre(f, *out, resolved) + ") are one file: one would overwrite the other");
  outputs.emplace(hash, ref);
}

}  // namespace

std::string resolvedPath(const std::string& path) {
  FolderCache folders;
  return resolveWith(folders, path);
}

void checkRunFiles(const RunFiles& files) {
  Check check{files, {}, {}, {}};
  for (uint32_t i = 0; i < files.inputs.size(); ++i) check.addInput(files.inputs[i], {-1, i});
  if (files.frameInputs)
    for (size_t k = 0; k < files.frames.size(); ++k) {
      const std::vector<RunFile> list = files.frameInputs(files.frames[k]);
      for (uint32_t i = 0; i < list.size(); ++i) check.addInput(list[i], {static_cast<int32_t>(k), i});
    }
  for (uint32_t i = 0; i < files.outputs.size(); ++i) check.addOutput(files.outputs[i], {-1, i});
  if (files.frameOutputs)
    for (size_t k = 0; k < files.frames.size(); ++k) {
      const std::vector<RunFile> list = files.frameOutputs(files.frames[k]);
      for (uint32_t i = 0; i < list.size(); ++i) check.addOutput(list[i], {static_cast<int32_t>(k), i});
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
