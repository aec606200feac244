#pragma once
// A run's input and output paths, and the check that no output is an input or another
// output. Commands call it once, before anything is written, so that a pattern such as
// `-o %V.exr` next to `--color left.exr` stops the run instead of overwriting its source.
//
// Paths are compared after resolving them: relative to the working folder, `.` and `..`,
// symbolic links of the folders and of an existing file itself (a link to the input is the
// input); a path that does not exist yet resolves as far as it exists and lexically after
// that (std::filesystem::weakly_canonical). The check covers every frame of the run: the
// files of each frame are listed by a function rather than stored, so a run of 10^5 frames
// with diagnostics (millions of names) keeps 16 bytes per name (its hash and where it is listed).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cli/pipeline/stereo_options.h"

namespace s3d::cli {

// A file that a run reads or writes, as messages name it.
struct RunFile {
  std::string path;          // as the run names it (a pattern expanded for its frame)
  std::string what;          // its role: "--color", "--stats", "left eye", "--diagnostics"
  std::optional<int> frame;  // its frame in a sequence; nullopt: not numbered (one file of the run)
};

// The files of one frame (in a fixed order: the same frame lists the same files).
using FrameFiles = std::function<std::vector<RunFile>(int frame)>;

// Everything a run reads and writes: the files of the whole run, and those of each frame of
// `frames` (the whole range of the run, not only the frames still to do).
struct RunFiles {
  std::vector<RunFile> inputs, outputs;  // once per run (a video, a still overlay, --stats)
  std::vector<int> frames;
  FrameFiles frameInputs, frameOutputs;  // may be empty (nothing per frame)
};

// The path as the check compares it: absolute, normal, links resolved (see above).
std::string resolvedPath(const std::string& path);

// Throws OptionError when an output is one of the inputs ("the output 'left.exr' (frame 1,
// left eye) is the input 'left.exr' (--color): it would be overwritten") or when two outputs
// are one file (one would overwrite the other). Inputs may share a file (a depth pattern equal
// to the color's). Time and memory O(files): one probe of a hash table per file.
void checkRunFiles(const RunFiles& files);

// The inputs of a StereoOptions run (convert, inspect): per frame the color and the separate
// depth file of an image plan (frameSource's names), or once the color and depth video of a
// video plan.
std::vector<RunFile> stereoRunInputs(const StereoOptions& opts, const FramePlan& plan);
std::vector<RunFile> stereoFrameInputs(const StereoOptions& opts, const FramePlan& plan, int frame);

}  // namespace s3d::cli
