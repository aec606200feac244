#pragma once
// The command-line side of the options: CLI11 checks every command uses, enum options, and
// the flags that `s3d convert` and `s3d inspect` share (into pipeline/stereo_options.h's
// StereoOptions). Strings become typed values once, when CLI11 parses: a bad enum value or
// number is a parse error that lists what is valid.

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/pipeline/stereo_options.h"

namespace s3d::cli {

// A CLI11 check that the value is a whole number (strtod syntax, "inf" too, never NaN) for
// which ok() holds; `range` names the rule in messages and help ("'x' is not <range>").
CLI::Validator numberCheck(std::function<bool(double)> ok, const std::string& range);

// A CLI11 check that parse(value) does not throw std::invalid_argument; its message is the
// error. `name` is the value's syntax in the help ("I/N", "FRAMES").
CLI::Validator parsedCheck(std::function<void(const std::string&)> parse, const std::string& name);

// Registers the shared options on a subcommand (inputs with --packed, rig, depth encoding,
// fill, filter, threads); values land in `opts` when it parses.
void addStereoOptions(CLI::App& app, StereoOptions& opts);

template <class T>
struct EnumOf {
  using type = T;
};
template <class E>
struct EnumOf<std::optional<E>> {
  using type = E;
};

// Registers an enum option: the value must be one of `names` (case-insensitive), and a bad
// one is rejected with a message listing them. T is an enum or std::optional of one.
template <class T>
CLI::Option* addEnumOption(CLI::App& app, const std::string& flags, T& target,
                           std::vector<std::pair<std::string, typename EnumOf<T>::type>> names,
                           const std::string& help) {
  std::vector<std::string> keys;
  for (const auto& [name, value] : names) keys.push_back(name);
  auto* opt = app.add_option_function<std::string>(
      flags,
      [&target, names](const std::string& text) {
        for (const auto& [name, value] : names)
          if (name == text) target = value;
      },
      help);
  opt->transform(CLI::IsMember(keys, CLI::ignore_case));  // transform: "ZBuffer" -> "zbuffer"
  return opt;
}

}  // namespace s3d::cli
