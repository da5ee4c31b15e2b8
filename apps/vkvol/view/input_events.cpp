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
                               {InputEvent::Type::Close, "close"},       {InputEvent::Type::Edit, "edit"}};
constexpr const char* kButtons[] = {"left", "middle", "right"};
constexpr const char* kKeys[] = {"1", "2", "3", "4", "5", "6", "t", "p", "+", "-", "s", "r", "q", "h"};

// Each edit kind and the fields it reads.
struct EditKind {
  const char* what;
  bool index, value, alpha, color, name;
};
constexpr EditKind kEdits[] = {
    {"tf-point", true, true, true, false, false},  {"tf-color", true, false, false, true, false},
    {"tf-add", false, true, true, false, false},   {"tf-remove", true, false, false, false, false},
    {"tf-preset", false, false, false, false, true}, {"tf-save", false, false, false, false, true},
    {"light-color", false, false, false, true, false}, {"light-intensity", false, true, false, false, false},
    {"phase-g", false, true, false, false, false}, {"blur-angle", false, true, false, false, false},
    {"surface-weight", false, true, false, false, false}, {"clip-add", false, false, false, false, false},
    {"clip-offset", true, true, false, false, false}, {"clip-remove", true, false, false, false, false},
    {"tf-transport", true, false, false, true, false}, {"indirect-model", false, false, false, false, true},
};
const EditKind* edit_kind(const std::string& what) {
  for (const EditKind& k : kEdits)
    if (what == k.what) return &k;
  return nullptr;
}

bool has_position(InputEvent::Type t) {
  return t == InputEvent::Type::Press || t == InputEvent::Type::Release || t == InputEvent::Type::Move;
}

}  // namespace

std::span<const char* const> edit_kinds() {
  static const std::vector<const char*> names = [] {
    std::vector<const char*> n;
    for (const EditKind& k : kEdits) n.push_back(k.what);
    return n;
  }();
  return names;
}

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
      static const char* known[] = {"t",      "type",  "button", "shift", "x",    "y",    "scroll", "key",
                                    "width",  "height", "what", "index", "value", "alpha", "color", "name"};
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
    if (ev.type == InputEvent::Type::Edit) {
      if (!e.contains("what") || !e["what"].is_string()) return bad("\"what\" must be a string");
      ev.what = e["what"].get<std::string>();
      const EditKind* kind = edit_kind(ev.what);
      if (!kind) {
        std::string names;
        for (const char* n : edit_kinds()) names += (names.empty() ? "" : ", ") + std::string(n);
        return bad("unknown edit \"" + ev.what + "\" (expected " + names + ")");
      }
      if (kind->index) {
        double index = 0.0;
        VKVOL_TRY(number("index", index));
        if (index < 0 || index > 1e6 || index != std::floor(index)) return bad("\"index\" must be a whole number >= 0");
        ev.index = int(index);
      }
      if (kind->value) VKVOL_TRY(number("value", ev.value));
      if (kind->alpha) VKVOL_TRY(number("alpha", ev.alpha));
      if (kind->color) {
        if (!e.contains("color") || !e["color"].is_array() || e["color"].size() != 3) return bad("\"color\" must be [r, g, b]");
        for (int c = 0; c < 3; ++c) {
          if (!e["color"][std::size_t(c)].is_number()) return bad("\"color\" must be [r, g, b]");
          ev.color[c] = e["color"][std::size_t(c)].get<double>();
          if (!std::isfinite(ev.color[c])) return bad("\"color\" must be finite");
        }
      }
      if (kind->name) {
        if (!e.contains("name") || !e["name"].is_string() || e["name"].get<std::string>().empty())
          return bad("\"name\" must be a non-empty string");
        ev.name = e["name"].get<std::string>();
      }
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
    if (ev.type == InputEvent::Type::Edit) {
      e["what"] = ev.what;
      if (const EditKind* kind = edit_kind(ev.what)) {
        if (kind->index) e["index"] = ev.index;
        if (kind->value) e["value"] = ev.value;
        if (kind->alpha) e["alpha"] = ev.alpha;
        if (kind->color) e["color"] = {ev.color.r, ev.color.g, ev.color.b};
        if (kind->name) e["name"] = ev.name;
      }
    }
    out += "  " + e.dump() + (i + 1 < events.size() ? ",\n" : "\n");
  }
  return out + "]}\n";
}

}  // namespace vkvol::cli::view
