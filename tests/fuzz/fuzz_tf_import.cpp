// Other tools' transfer functions (ParaView preset JSON, 3D Slicer .vp and presets XML): any bytes
// import or fail cleanly; what imports must validate and bake to a finite table. The first byte
// picks the format ('P', 'V', 'X', else by its value mod 3), the rest is the file.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "scene/json_util.h"
#include "scene/transfer_import.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace vkvol;
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const int format = data[0] == 'P' ? 0 : data[0] == 'V' ? 1 : data[0] == 'X' ? 2 : data[0] % 3;
  std::vector<std::string> warnings;
  Result<TransferFunction> tf = Error{ErrorCode::Parse, "not imported", 0};
  if (format == 0) {
    auto j = json_util::parse_text(text, "fuzz.json");
    if (!j.ok() || !transfer_import::is_paraview_preset(*j)) return 0;
    tf = transfer_import::from_paraview(*j, "", "fuzz.json", warnings);
  } else if (format == 1) {
    tf = transfer_import::from_slicer_vp(text, "fuzz.vp", warnings);
  } else {
    tf = transfer_import::from_slicer_presets(text, "", "fuzz.xml", warnings);
  }
  if (!tf.ok()) return 0;
  if (!tf->validate().ok()) __builtin_trap();  // the importer accepted what validate() rejects
  for (double lo : {-1000.0, 0.0})
    for (const auto& e : tf->bake(lo, lo + 3000.0, 64).entries)
      if (!std::isfinite(e.r) || !std::isfinite(e.g) || !std::isfinite(e.b) || !std::isfinite(e.a)) __builtin_trap();
  return 0;
}
