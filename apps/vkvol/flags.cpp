#include "flags.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>

namespace vkvol::cli {
namespace {

constexpr std::size_t kHelpWidth = 100;
constexpr std::size_t kNameColumn = 26;  // where help text starts

// Words of `text` in lines of at most `width` characters.
std::vector<std::string> wrap(const std::string& text, std::size_t width) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream words(text);
  for (std::string w; words >> w;) {
    if (!line.empty() && line.size() + 1 + w.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + w;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

const Flag* find_flag(const Command& command, std::string_view name) {
  for (const FlagGroup& g : command.groups)
    for (const Flag& f : g.flags)
      if (f.name == name) return &f;
  return nullptr;
}

}  // namespace

Result<ParsedArgs> parse_args(const Command& command, std::span<const std::string> args) {
  ParsedArgs parsed;
  const std::string who = "vkvol " + command.name;
  bool only_operands = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (!only_operands && (arg == "-h" || arg == "--help")) {
      parsed.help = true;
      continue;
    }
    if (!only_operands && arg == "--") {
      only_operands = true;
      continue;
    }
    if (only_operands || arg.empty() || arg[0] != '-' || arg == "-") {
      if (command.max_operands >= 0 && int(parsed.operands.size()) >= command.max_operands)
        return value::usage(who + ": unexpected argument '" + arg + "'");
      parsed.operands.push_back(arg);
      continue;
    }
    std::string_view name = arg;
    std::optional<std::string_view> inline_value;
    if (const std::size_t eq = name.find('='); eq != std::string_view::npos && name.rfind("--", 0) == 0) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const Flag* flag = find_flag(command, name);
    if (!flag)
      return value::usage(who + ": unknown option '" + std::string(name) + "' (see " + who + " --help)");
    std::string_view v;
    if (!flag->value.empty()) {
      if (inline_value) {
        v = *inline_value;
      } else if (i + 1 < args.size()) {
        v = args[++i];
      } else {
        return value::usage(std::string(name) + ": missing value");
      }
    } else if (inline_value) {
      return value::usage(std::string(name) + ": takes no value");
    }
    VKVOL_TRY(flag->apply(v));
  }
  return parsed;
}

std::string help_text(const Command& command) {
  std::string out = command.usage + "\n";
  for (const std::string& l : wrap(command.summary, kHelpWidth - 2)) out += "  " + l + "\n";
  for (const FlagGroup& g : command.groups) {
    out += "\n";
    if (!g.title.empty()) out += "  " + g.title + ":\n";
    for (const Flag& f : g.flags) {
      std::string head = "  " + f.name + (f.value.empty() ? "" : " " + f.value);
      const std::string text = f.help + " [default: " + f.default_text + "]";
      const std::vector<std::string> lines = wrap(text, kHelpWidth - kNameColumn);
      if (head.size() + 1 > kNameColumn) {
        out += head + "\n";
        head.clear();
      }
      for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string lead = i == 0 ? head : "";
        out += lead + std::string(kNameColumn - lead.size(), ' ') + lines[i] + "\n";
      }
    }
  }
  return out;
}

namespace value {

Error usage(const std::string& message) { return make_error(ErrorCode::InvalidArgument, message); }

Result<std::int64_t> integer(std::string_view flag, std::string_view text, std::int64_t lo, std::int64_t hi) {
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size())
    return usage(std::string(flag) + ": expected an integer, got '" + std::string(text) + "'");
  if (v < lo || v > hi)
    return usage(std::string(flag) + ": " + std::string(text) + " is outside [" + std::to_string(lo) + ", " +
                 std::to_string(hi) + "]");
  return v;
}

Result<double> number(std::string_view flag, std::string_view text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    return usage(std::string(flag) + ": expected a finite number, got '" + std::string(text) + "'");
  return v;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> out;
  for (;;) {
    const std::size_t at = text.find(separator);
    out.push_back(text.substr(0, at));
    if (at == std::string_view::npos) return out;
    text = text.substr(at + 1);
  }
}

Result<std::vector<double>> numbers(std::string_view flag, std::string_view text, std::size_t n) {
  std::vector<double> out;
  const auto parts = split(text);
  const auto bad = [&] {
    return usage(std::string(flag) + ": expected " + (n ? std::to_string(n) + " comma-separated numbers" : "comma-separated numbers") +
                 ", got '" + std::string(text) + "'");
  };
  if (n != 0 && parts.size() != n) return bad();
  for (std::string_view p : parts) {
    auto v = number(flag, p);
    if (!v.ok()) return bad();
    out.push_back(*v);
  }
  return out;
}

Result<std::vector<std::int64_t>> integers(std::string_view flag, std::string_view text, std::size_t n,
                                           std::int64_t lo, std::int64_t hi) {
  std::vector<std::int64_t> out;
  const auto parts = split(text);
  if (n != 0 && parts.size() != n)
    return usage(std::string(flag) + ": expected " + std::to_string(n) + " comma-separated integers, got '" +
                 std::string(text) + "'");
  for (std::string_view p : parts) {
    VKVOL_ASSIGN(const std::int64_t v, integer(flag, p, lo, hi));
    out.push_back(v);
  }
  return out;
}

Result<glm::dvec3> vec3(std::string_view flag, std::string_view text) {
  VKVOL_ASSIGN(const std::vector<double> v, numbers(flag, text, 3));
  return glm::dvec3(v[0], v[1], v[2]);
}

Result<glm::dvec3> direction(std::string_view flag, std::string_view text) {
  VKVOL_ASSIGN(const glm::dvec3 v, vec3(flag, text));
  if (!(glm::length(v) > 0.0) || !std::isfinite(glm::length(v)))
    return usage(std::string(flag) + ": must be a non-zero, finite vector");
  return v;
}

Result<glm::ivec2> size(std::string_view flag, std::string_view text, int max) {
  const std::size_t x = text.find('x');
  const auto bad = [&] { return usage(std::string(flag) + ": expected WxH (e.g. 512x512), got '" + std::string(text) + "'"); };
  if (x == std::string_view::npos) return bad();
  auto w = integer(flag, text.substr(0, x), INT64_MIN, INT64_MAX);
  auto h = integer(flag, text.substr(x + 1), INT64_MIN, INT64_MAX);
  if (!w.ok() || !h.ok()) return bad();
  if (*w < 1 || *w > max || *h < 1 || *h > max)
    return usage(std::string(flag) + ": width and height must be in [1, " + std::to_string(max) + "], got '" +
                 std::string(text) + "'");
  return glm::ivec2(int(*w), int(*h));
}

Result<std::string> nonempty(std::string_view flag, std::string_view text) {
  if (text.empty()) return usage(std::string(flag) + ": must not be empty");
  return std::string(text);
}

}  // namespace value

namespace flag {

Flag on(std::string name, std::string help, bool& target, std::string default_text) {
  return {std::move(name), "", std::move(help), std::move(default_text), [&target](std::string_view) -> Result<void> {
            target = true;
            return {};
          }};
}

namespace {
template <class Target>
Flag text_into(std::string name, std::string value, std::string help, std::string default_text, Target& target) {
  std::string flag = name;
  return {std::move(name), std::move(value), std::move(help), std::move(default_text),
          [flag, &target](std::string_view v) -> Result<void> {
            VKVOL_ASSIGN(target, value::nonempty(flag, v));
            return {};
          }};
}
template <class Target>
Flag size_into(std::string name, std::string help, std::string default_text, Target& target) {
  std::string flag = name;
  return {std::move(name), "WxH", std::move(help), std::move(default_text),
          [flag, &target](std::string_view v) -> Result<void> {
            VKVOL_ASSIGN(target, value::size(flag, v, RenderSettings::kMaxImageSize));
            return {};
          }};
}
}  // namespace

Flag text(std::string name, std::string value, std::string help, std::string default_text, std::string& target) {
  return text_into(std::move(name), std::move(value), std::move(help), std::move(default_text), target);
}
Flag text(std::string name, std::string value, std::string help, std::string default_text,
          std::optional<std::string>& target) {
  return text_into(std::move(name), std::move(value), std::move(help), std::move(default_text), target);
}
Flag size(std::string name, std::string help, std::string default_text, glm::ivec2& target) {
  return size_into(std::move(name), std::move(help), std::move(default_text), target);
}
Flag size(std::string name, std::string help, std::string default_text, std::optional<glm::ivec2>& target) {
  return size_into(std::move(name), std::move(help), std::move(default_text), target);
}

Flag precision(std::string help, std::string default_text, std::optional<Precision>& target) {
  return {"--precision", "8|16f|32f|auto", std::move(help), std::move(default_text),
          [&target](std::string_view v) -> Result<void> {
            auto p = parse_precision(v);
            if (!p.ok()) return value::usage("--precision: " + p.error().message);
            target = *p;
            return {};
          }};
}

Flag reference_step(std::string help, std::string default_text, double& target) {
  return {"--reference-step", "D", std::move(help), std::move(default_text),
          [&target](std::string_view v) -> Result<void> {
            VKVOL_ASSIGN(const double step, value::number("--reference-step", v));
            if (step < 0.0) return value::usage("--reference-step: must be >= 0");
            target = step;
            return {};
          }};
}

Flag reference_light_rays(int& target) {
  return {"--reference-light-rays", "N",
          "the CPU reference's light grid for shadows and translucency: N x N rays from the light; 0 follows "
          "the data (rays no farther apart than a voxel or a pixel, at least 192, within 512 MiB; "
          "translucency: 192)",
          std::to_string(target), [&target](std::string_view v) -> Result<void> {
            VKVOL_ASSIGN(const std::int64_t n, value::integer("--reference-light-rays", v, 0, 4096));
            if (n == 1) return value::usage("--reference-light-rays: must be 0 (follow the data) or at least 2");
            target = int(n);
            return {};
          }};
}

Flag device(std::string& target) {
  return text("--device", "NAME|INDEX", "Vulkan device (see vkvol info --devices)",
              "$VKVOL_DEVICE, else discrete > integrated > cpu", target);
}

}  // namespace flag

std::string format_size(glm::ivec2 size) { return std::to_string(size.x) + "x" + std::to_string(size.y); }

std::string format_number(double v) {
  std::ostringstream ss;
  ss << v;
  return ss.str();
}
std::string format_vec(glm::dvec3 v) { return format_number(v.x) + "," + format_number(v.y) + "," + format_number(v.z); }
std::string format_vec(glm::dvec4 v) {
  return format_number(v.x) + "," + format_number(v.y) + "," + format_number(v.z) + "," + format_number(v.w);
}

}  // namespace vkvol::cli
