#pragma once
// Frame ranges and file-name patterns of image sequences, as Nuke writes them:
// a run of N '#' is the frame number padded to N digits, %d / %0Nd likewise (printf),
// %V is the view name ("left"/"right"), %v its first letter ("l"/"r"). A frame needing more
// digits than the field gets them all (# with 123 -> "123"); a negative frame is "-" then the
// padded magnitude (#### and %04d with -5 -> "-0005"). "%%" is one '%'; any other '%' is a
// plain character.

#include <string>
#include <vector>

namespace s3d {

// Parses "7", "1-48", "1-48x2", and comma lists of those ("1-10,20,30-40x5"), in order
// (duplicates kept); frames may be negative ("-3--1"), spaces around items are allowed.
// Throws std::invalid_argument with the offending text for anything else (B < A, step <= 0).
std::vector<int> parseFrames(const std::string& text);

// The frames as parseFrames reads them back, in their order: steady runs become "A-B" (step 1,
// two frames or more) or "A-BxS" (three or more), the rest single numbers, comma-separated
// ("1-12,14,20-40x5"). Empty for no frames.
std::string formatFrames(const std::vector<int>& frames);

// True when the pattern holds a frame-number field ('#' run or %d / %0Nd).
bool hasFrameField(const std::string& pattern);

// True when the pattern holds a view field (%V or %v).
bool hasViewField(const std::string& pattern);

// Expands the frame and view fields. view may be empty when the pattern has no view field;
// a view field with an empty view throws std::invalid_argument.
std::string expandPattern(const std::string& pattern, int frame, const std::string& view = "");

}  // namespace s3d
