# vkvol_warnings: an INTERFACE target carrying the project's warning flags.
add_library(vkvol_warnings INTERFACE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # Vulkan structs are zero-initialised as {VK_STRUCTURE_TYPE_...}: missing-field warnings are noise.
  target_compile_options(vkvol_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                         -Wnon-virtual-dtor -Wno-missing-field-initializers -Wcast-align -Wnull-dereference)
  # GCC's -Wdouble-promotion flags float arithmetic silently done in double, the mistake it is for;
  # Clang's also flags every exact widening of float storage into double math, which the
  # references do on purpose.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(vkvol_warnings INTERFACE -Wdouble-promotion)
  endif()
  if(VKVOL_WARNINGS_AS_ERRORS)
    target_compile_options(vkvol_warnings INTERFACE -Werror)
  endif()
endif()
