# VKVOL_SANITIZE: a comma-separated list for -fsanitize (e.g. "address,undefined"), applied to every
# target of this build. UBSan findings abort instead of printing and carrying on, so a test that
# triggers one fails.
set(VKVOL_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined (GCC or Clang)")
if(VKVOL_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "VKVOL_SANITIZE needs GCC or Clang")
  endif()
  set(vkvol_sanitize_flags -fsanitize=${VKVOL_SANITIZE} -fno-omit-frame-pointer)
  if(VKVOL_SANITIZE MATCHES "undefined")
    list(APPEND vkvol_sanitize_flags -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${vkvol_sanitize_flags})
  add_link_options(-fsanitize=${VKVOL_SANITIZE})
  message(STATUS "vkvol: building with -fsanitize=${VKVOL_SANITIZE}")
endif()
