#include "vkvol/version.h"

namespace vkvol {

Version version() { return {VKVOL_VERSION_MAJOR, VKVOL_VERSION_MINOR, VKVOL_VERSION_PATCH}; }
const char* version_string() { return VKVOL_VERSION_STRING; }

}  // namespace vkvol
