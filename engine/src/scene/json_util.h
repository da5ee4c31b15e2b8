// Strict JSON reading for the scene and transfer-function files: every value is type-checked and
// every error names the source file and the key path ("points[2].alpha"). Internal to the engine;
// no nlohmann exception escapes these helpers.
#pragma once

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "util/text.h"
#include "vkvol/result.h"

namespace vkvol::json_util {

using Json = nlohmann::json;

// Where a value sits: the file and the key path inside it.
struct Where {
  std::string_view source;
  std::string path;

  Where key(std::string_view name) const {
    return {source, path.empty() ? std::string(name) : path + "." + std::string(name)};
  }
  Where index(std::size_t i) const { return {source, path + "[" + std::to_string(i) + "]"}; }
};

inline Error error_at(ErrorCode code, const Where& where, const std::string& what) {
  return make_error(code, util::printable(where.source) + ": '" + util::printable(where.path) + "' " + what);
}

// Parses a whole document. Stricter than JSON itself in two ways docs/FORMATS.md promises: a key
// repeated within one object is an error (JSON leaves it to the reader, and "last wins" hides
// typos), and so is a NUL byte anywhere (text after one would be invisible to most tools).
inline Result<Json> parse_text(std::string_view text, std::string_view source) {
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos)
    return make_error(ErrorCode::Parse, util::printable(source) + ": invalid JSON: a NUL byte at offset " +
                                            std::to_string(nul));
  std::vector<std::set<std::string>> keys;  // of each object being parsed, innermost last
  std::string duplicate;
  const Json::parser_callback_t check = [&](int, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start: keys.emplace_back(); break;
      case Json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case Json::parse_event_t::key:
        if (!keys.empty() && !keys.back().insert(parsed.get<std::string>()).second && duplicate.empty())
          duplicate = parsed.get<std::string>();
        break;
      default: break;
    }
    return true;
  };
  try {
    Json j = Json::parse(text.begin(), text.end(), check);
    if (!duplicate.empty())
      return make_error(ErrorCode::Parse, util::printable(source) + ": invalid JSON: key '" +
                                              util::printable(duplicate) + "' appears twice in one object");
    return j;
  } catch (const Json::exception& e) {
    return make_error(ErrorCode::Parse, util::printable(source) + ": invalid JSON: " + util::printable(e.what()));
  }
}

inline Result<void> expect_object(const Json& j, const Where& where) {
  if (!j.is_object()) return error_at(ErrorCode::Parse, where, "must be an object");
  return {};
}

// Rejects keys outside `allowed`, so a typo is an error rather than a silently ignored setting.
inline Result<void> check_keys(const Json& object, const Where& where,
                               std::initializer_list<std::string_view> allowed) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = false;
    for (std::string_view a : allowed) known = known || it.key() == a;
    if (!known) {
      return make_error(ErrorCode::Parse, util::printable(where.source) + ": unknown key '" +
                                              util::printable(where.key(it.key()).path) + "'");
    }
  }
  return {};
}

inline Result<double> get_number(const Json& j, const Where& where) {
  if (!j.is_number()) return error_at(ErrorCode::Parse, where, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v)) return error_at(ErrorCode::InvalidArgument, where, "must be finite");
  return v;
}

inline Result<std::int64_t> get_integer(const Json& j, const Where& where) {
  if (!j.is_number_integer()) return error_at(ErrorCode::Parse, where, "must be an integer");
  if (j.is_number_unsigned() && j.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) {
    return error_at(ErrorCode::InvalidArgument, where, "is too large");
  }
  return j.get<std::int64_t>();
}

// An integer that must fit an int and lie in [lo, hi].
inline Result<int> get_int_in(const Json& j, const Where& where, std::int64_t lo, std::int64_t hi) {
  VKVOL_ASSIGN(const std::int64_t v, get_integer(j, where));
  if (v < lo || v > hi) {
    return error_at(ErrorCode::InvalidArgument, where,
                    "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
                        std::to_string(v) + ")");
  }
  return static_cast<int>(v);
}

inline Result<bool> get_bool(const Json& j, const Where& where) {
  if (!j.is_boolean()) return error_at(ErrorCode::Parse, where, "must be true or false");
  return j.get<bool>();
}

inline Result<std::string> get_string(const Json& j, const Where& where) {
  if (!j.is_string()) return error_at(ErrorCode::Parse, where, "must be a string");
  return j.get<std::string>();
}

// An array of exactly N finite numbers.
template <int N>
inline Result<glm::vec<N, double>> get_vec(const Json& j, const Where& where) {
  if (!j.is_array() || j.size() != static_cast<std::size_t>(N)) {
    return error_at(ErrorCode::Parse, where, "must be an array of " + std::to_string(N) + " numbers");
  }
  glm::vec<N, double> v(0.0);
  for (int i = 0; i < N; ++i) {
    VKVOL_ASSIGN(v[i], get_number(j[static_cast<std::size_t>(i)], where.index(static_cast<std::size_t>(i))));
  }
  return v;
}

}  // namespace vkvol::json_util
