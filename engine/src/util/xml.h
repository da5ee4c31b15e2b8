// A small XML reader for the formats vkvol reads (VTK image data, 3D Slicer presets): elements,
// attributes and character data, with the five predefined entities; no DTDs or namespaces.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "vkvol/result.h"

namespace vkvol::util {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;  // character data directly inside
  std::vector<XmlElement> children;

  const std::string* attribute(const std::string& key) const;
  const XmlElement* child(const std::string& child_name) const;
};

struct XmlOptions {
  std::string kind = "XML";  // how errors name the document: "invalid <kind>: ..."
  // An element whose content is not XML (VTK's <AppendedData>): reading stops after its start
  // tag and `stopped_at` is the offset just past it.
  std::string stop_at;
  int max_depth = 32;
};

// The document element of `text`; errors name `path` and the byte offset.
Result<XmlElement> parse_xml(std::string_view text, const std::string& path, const XmlOptions& options,
                             std::optional<std::uint64_t>* stopped_at = nullptr);

}  // namespace vkvol::util
