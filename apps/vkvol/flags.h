// The command-line vocabulary every vkvol command shares: a table of flags, each with its value,
// help text and default, parsed by one parser and printed by one help formatter, so a flag cannot
// exist without its help line and its help cannot describe a flag that is not there.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vkvol/render_settings.h"
#include "vkvol/result.h"

namespace vkvol::cli {

struct Flag {
  std::string name;          // "--slices", "-o"
  std::string value;         // what it takes, for help ("N", "WxH"); empty for a switch
  std::string help;          // what it does; wrapped to the help's width
  std::string default_text;  // printed as [default: ...]
  std::function<Result<void>(std::string_view value)> apply;
};

struct FlagGroup {
  std::string title;  // empty: the command's own flags
  std::vector<Flag> flags;
};

// A command: its usage line, what it does, and its flags. Operands are the words that are not
// flags; `max_operands` < 0 allows any number.
struct Command {
  std::string name;     // "render"
  std::string usage;    // "vkvol render [SCENE.json|VOLUME] [options] -o OUT.png|OUT.exr"
  std::string summary;  // one paragraph
  std::vector<FlagGroup> groups;
  int max_operands = 1;
};

struct ParsedArgs {
  bool help = false;  // -h or --help was given
  std::vector<std::string> operands;
};

// Parses `args` (the words after the command) against the table, applying each flag in order.
// Accepts --flag value and --flag=value; "--" ends the flags. Every error is a usage error whose
// message names the flag.
Result<ParsedArgs> parse_args(const Command& command, std::span<const std::string> args);

// The command's help: usage, summary, then every flag with its default, grouped.
std::string help_text(const Command& command);

// Value parsers for flag tables; each error message starts with the flag's name.
namespace value {
Error usage(const std::string& message);
Result<std::int64_t> integer(std::string_view flag, std::string_view text, std::int64_t lo, std::int64_t hi);
Result<double> number(std::string_view flag, std::string_view text);
// A list of exactly n comma-separated finite numbers (n = 0: any count >= 1).
Result<std::vector<double>> numbers(std::string_view flag, std::string_view text, std::size_t n);
Result<std::vector<std::int64_t>> integers(std::string_view flag, std::string_view text, std::size_t n,
                                           std::int64_t lo, std::int64_t hi);
Result<glm::dvec3> vec3(std::string_view flag, std::string_view text);
Result<glm::dvec3> direction(std::string_view flag, std::string_view text);  // non-zero
Result<glm::ivec2> size(std::string_view flag, std::string_view text, int max);  // WxH
Result<std::string> nonempty(std::string_view flag, std::string_view text);
std::vector<std::string_view> split(std::string_view text, char separator = ',');
}  // namespace value

// Flag kinds more than one command has: each kind's parsing and checks are written once, the
// command gives the name, help and default. A target changes only when its value parses.
namespace flag {
// A switch: sets the target to true. Help prints the default, "off" unless given.
Flag on(std::string name, std::string help, bool& target, std::string default_text = "off");
// A non-empty word (a path, a device name).
Flag text(std::string name, std::string value, std::string help, std::string default_text, std::string& target);
Flag text(std::string name, std::string value, std::string help, std::string default_text,
          std::optional<std::string>& target);
// WxH, each side 1 to RenderSettings::kMaxImageSize.
Flag size(std::string name, std::string help, std::string default_text, glm::ivec2& target);
Flag size(std::string name, std::string help, std::string default_text, std::optional<glm::ivec2>& target);
// --precision 8|16f|32f|auto.
Flag precision(std::string help, std::string default_text, std::optional<Precision>& target);
// --reference-step D: the CPU reference's ray-march step, >= 0 (0: its default).
Flag reference_step(std::string help, std::string default_text, double& target);
// --reference-light-rays N: the single-scattering reference's light grid, N × N rays.
Flag reference_light_rays(int& target);
// --device NAME|INDEX, the same for every command.
Flag device(std::string& target);
}  // namespace flag

// "64x48".
std::string format_size(glm::ivec2 size);

// Numbers as help and messages print them: six significant digits (not a round trip).
std::string format_number(double v);
std::string format_vec(glm::dvec3 v);
std::string format_vec(glm::dvec4 v);

}  // namespace vkvol::cli
