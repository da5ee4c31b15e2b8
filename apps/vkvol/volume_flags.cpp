#include "volume_flags.h"

namespace vkvol::cli {

void VolumeFlags::apply_to(LoadOptions& load) const {
  if (raw_dims) load.raw.dims = *raw_dims;
  if (raw_type) load.raw.type = *raw_type;
  if (raw_spacing) load.raw.spacing = *raw_spacing;
  if (raw_origin) load.raw.origin = *raw_origin;
  if (raw_big_endian) load.raw.big_endian = true;
  if (raw_header_bytes) load.raw.header_bytes = *raw_header_bytes;
  if (component) load.component = *component;
}

FlagGroup volume_flag_group(VolumeFlags& o) {
  const RawLayout raw;
  std::string types;
  for (std::string_view t : raw_sample_types()) types += (types.empty() ? "" : ", ") + std::string(t);
  return {"Volume loading",
          {
              {"--raw-dims", "X,Y,Z", "dims of a headerless .raw file (required for .raw)", "none",
               [&o](std::string_view v) -> Result<void> {
                 VKVOL_ASSIGN(const auto d, value::integers("--raw-dims", v, 3, 1, 1 << 30));
                 o.raw_dims = glm::ivec3(int(d[0]), int(d[1]), int(d[2]));
                 return {};
               }},
              {"--raw-type", "T", "sample type of a .raw file: " + types + " (required for .raw)", "none",
               [&o](std::string_view v) -> Result<void> {
                 for (std::string_view t : raw_sample_types())
                   if (v == t) {
                     o.raw_type = std::string(v);
                     return {};
                   }
                 std::string list;
                 for (std::string_view t : raw_sample_types()) list += (list.empty() ? "" : ", ") + std::string(t);
                 return value::usage("--raw-type: expected one of " + list + ", got '" + std::string(v) + "'");
               }},
              {"--raw-spacing", "X,Y,Z", "voxel spacing of a .raw file, world units", format_vec(raw.spacing),
               [&o](std::string_view v) -> Result<void> {
                 VKVOL_ASSIGN(const glm::dvec3 s, value::vec3("--raw-spacing", v));
                 if (!(s.x > 0.0 && s.y > 0.0 && s.z > 0.0)) return value::usage("--raw-spacing: every spacing must be > 0");
                 o.raw_spacing = s;
                 return {};
               }},
              {"--raw-origin", "X,Y,Z", "world position of voxel (0,0,0) of a .raw file", format_vec(raw.origin),
               [&o](std::string_view v) -> Result<void> {
                 VKVOL_ASSIGN(o.raw_origin, value::vec3("--raw-origin", v));
                 return {};
               }},
              flag::on("--raw-big-endian", "multi-byte samples of a .raw file are big-endian", o.raw_big_endian,
                       "off (little-endian)"),
              {"--raw-header", "BYTES", "bytes to skip before the samples of a .raw file", std::to_string(raw.header_bytes),
               [&o](std::string_view v) -> Result<void> {
                 VKVOL_ASSIGN(const std::int64_t h, value::integer("--raw-header", v, 0, INT64_MAX));
                 o.raw_header_bytes = std::uint64_t(h);
                 return {};
               }},
              {"--component", "N", "which component of multi-component data to render", "none; data must have one",
               [&o](std::string_view v) -> Result<void> {
                 VKVOL_ASSIGN(const std::int64_t c, value::integer("--component", v, 0, 1 << 20));
                 o.component = int(c);
                 return {};
               }},
          }};
}

}  // namespace vkvol::cli
