# VKVOL_COMMON_HEADERS: the standard-library and GLM headers that nearly every vkvol source reaches
# through the public headers. Parsing them is a quarter to three quarters of an engine file's
# compile time (GCC's -ftime-report: 78 % of slicing/half_angle.cpp, 53 % of render/half_angle.cpp,
# 26 % of the JSON-heavy scene_file.cpp), so each target that names them compiles them once, into a
# precompiled header of its own: the targets' include roots and flags differ, so one header cannot
# serve them all.
set(VKVOL_COMMON_HEADERS <algorithm> <array> <cmath> <cstdint> <cstring> <filesystem> <functional>
    <limits> <memory> <optional> <span> <sstream> <string> <string_view> <vector> <glm/glm.hpp>)
