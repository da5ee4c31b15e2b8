# vkvol_warnings: an INTERFACE target carrying the project's warning flags.
add_library(vkvol_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # Vulkan structs are zero-initialised as {VK_STRUCTURE_TYPE_...}: missing-field warnings are noise.
  target_compile_options(vkvol_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                         -Wnon-virtual-dtor -Wno-missing-field-initializers -Wcast-align -Wnull-dereference -Wdouble-promotion)
  if(VKVOL_WARNINGS_AS_ERRORS)
    target_compile_options(vkvol_warnings INTERFACE -Werror)
  endif()
endif()
