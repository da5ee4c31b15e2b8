#include "view/input_events.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

namespace vkvol::cli::view {
namespace {

using Json = nlohmann::json;

struct TypeName {
  InputEvent::Type type;
  const char* name;
};
constexpr TypeName kTypes[] = {{InputEvent::Type::Press, "press"},       {InputEvent::Type::Release, "release"},
                               {InputEvent::Type::Move, "move"},         {InputEvent::Type::Scroll, "scroll"},
                               {InputEvent::Type::Key, "key"},           {InputEvent::Type::Resize, "resize"},
                               {InputEvent::Type::Minimize, "minimize"}, {InputEvent::Type::Restore, "restore"},
                               {InputEvent::Type::Close, "close"}};
constexpr const char* kButtons[] = {"left", "middle", "right"};
constexpr const char* kKeys[] = {"1", "2", "3", "4", "5", "6", "t", "p", "+", "-", "s", "r", "q"};

bool has_position(InputEvent::Type t) {
  return t == InputEvent::Type::Press || t == InputEvent::Type::Release || t == InputEvent::Type::Move;
}

}  // namespace

const char* to_string(InputEvent::Type type) {
  for (const TypeName& t : kTypes)
    if (t.type == type) return t.name;
  return "?";
}

Result<std::vector<InputEvent>> parse_events(const std::string& json_text, const std::string& source) {
  Json doc;
  try {
    doc = Json::parse(json_text);
  } catch (const Json::exception& e) {
    return make_error(ErrorCode::Parse, source + ": not JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("events") || !doc["events"].is_array())
    return make_error(ErrorCode::InvalidArgument, source + ": expected an object with an \"events\" array");
  std::vector<InputEvent> events;
  double last_t = 0.0;
  for (std::size_t i = 0; i < doc["events"].size(); ++i) {
    const Json& e = doc["events"][i];
    const std::string where = source + ": event " + std::to_string(i);
    const auto bad = [&](const std::string& what) { return make_error(ErrorCode::InvalidArgument, where + ": " + what); };
    if (!e.is_object()) return bad("not an object");
    const auto number = [&](const char* key, double& out) -> Result<void> {
      if (!e.contains(key) || !e[key].is_number() || !std::isfinite(e[key].get<double>()))
        return bad(std::string("\"") + key + "\" must be a finite number");
      out = e[key].get<double>();
      return {};
    };
    InputEvent ev;
    for (const auto& [key, _] : e.items()) {
      static const char* known[] = {"t", "type", "button", "shift", "x", "y", "scroll", "key", "width", "height"};
      bool ok = false;
      for (const char* k : known) ok = ok || key == k;
      if (!ok) return bad("unknown key \"" + key + "\"");
    }
    VKVOL_TRY(number("t", ev.t_ms));
    if (ev.t_ms < last_t) return bad("\"t\" " + std::to_string(ev.t_ms) + " is before the previous event's");
    last_t = ev.t_ms;
    if (!e.contains("type") || !e["type"].is_string()) return bad("\"type\" must be a string");
    const std::string type = e["type"].get<std::string>();
    bool found = false;
    for (const TypeName& t : kTypes)
      if (type == t.name) {
        ev.type = t.type;
        found = true;
      }
    if (!found) {
      std::string names;
      for (const TypeName& t : kTypes) names += (names.empty() ? "" : ", ") + std::string(t.name);
      return bad("unknown type \"" + type + "\" (expected " + names + ")");
    }
    if (has_position(ev.type)) {
      VKVOL_TRY(number("x", ev.x));
      VKVOL_TRY(number("y", ev.y));
    }
    if (ev.type == InputEvent::Type::Press || ev.type == InputEvent::Type::Release) {
      if (!e.contains("button") || !e["button"].is_string()) return bad("\"button\" must be left, middle or right");
      const std::string b = e["button"].get<std::string>();
      found = false;
      for (int k = 0; k < 3; ++k)
        if (b == kButtons[k]) {
          ev.button = Button(k);
          found = true;
        }
      if (!found) return bad("\"button\" must be left, middle or right, got \"" + b + "\"");
      if (e.contains("shift")) {
        if (!e["shift"].is_boolean()) return bad("\"shift\" must be true or false");
        ev.shift = e["shift"].get<bool>();
      }
    }
    if (ev.type == InputEvent::Type::Scroll) VKVOL_TRY(number("scroll", ev.scroll));
    if (ev.type == InputEvent::Type::Key) {
      if (!e.contains("key") || !e["key"].is_string()) return bad("\"key\" must be a string");
      ev.key = e["key"].get<std::string>();
      found = false;
      for (const char* k : kKeys) found = found || ev.key == k;
      if (!found) return bad("unknown key \"" + ev.key + "\" (see vkvol view --help)");
    }
    if (ev.type == InputEvent::Type::Resize) {
      double w = 0.0, h = 0.0;
      VKVOL_TRY(number("width", w));
      VKVOL_TRY(number("height", h));
      if (w < 1 || h < 1 || w > 16384 || h > 16384 || w != std::floor(w) || h != std::floor(h))
        return bad("\"width\" and \"height\" must be whole numbers from 1 to 16384");
      ev.width = int(w);
      ev.height = int(h);
    }
    events.push_back(ev);
  }
  return events;
}

Result<std::vector<InputEvent>> read_events(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(ErrorCode::Io, "cannot read events file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_events(text.str(), path);
}

std::string events_json(const std::vector<InputEvent>& events) {
  // One event a line, so a recording diffs and edits by hand.
  std::string out = "{\"events\": [\n";
  for (std::size_t i = 0; i < events.size(); ++i) {
    const InputEvent& ev = events[i];
    Json e;
    e["t"] = ev.t_ms;
    e["type"] = to_string(ev.type);
    if (has_position(ev.type)) {
      e["x"] = ev.x;
      e["y"] = ev.y;
    }
    if (ev.type == InputEvent::Type::Press || ev.type == InputEvent::Type::Release) {
      e["button"] = kButtons[int(ev.button)];
      if (ev.shift) e["shift"] = true;
    }
    if (ev.type == InputEvent::Type::Scroll) e["scroll"] = ev.scroll;
    if (ev.type == InputEvent::Type::Key) e["key"] = ev.key;
    if (ev.type == InputEvent::Type::Resize) {
      e["width"] = ev.width;
      e["height"] = ev.height;
    }
    out += "  " + e.dump() + (i + 1 < events.size() ? ",\n" : "\n");
  }
  return out + "]}\n";
}

}  // namespace vkvol::cli::view
