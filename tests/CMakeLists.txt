find_package(GTest REQUIRED)
include(GoogleTest)

# Test support shared by every test binary (fixtures, temp dirs, the GPU engine with validation).
add_library(vkvol_test_support STATIC support/test_support.cpp support/test_volumes.cpp support/volume_files.cpp)
target_include_directories(vkvol_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support
                           ${PROJECT_SOURCE_DIR}/engine/src ${PROJECT_SOURCE_DIR}/shaders/shared)
target_link_libraries(vkvol_test_support PUBLIC vkvol::engine GTest::gtest vkvol_warnings ${VTK_LIBRARIES} ZLIB::ZLIB)
target_compile_definitions(vkvol_test_support PUBLIC
  VKVOL_CLI_PATH="$<TARGET_FILE:vkvol>" VKVOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Parsing GoogleTest and the standard library is half of a test file's compile time: each test
# binary compiles them once (its own precompiled header; the binaries' flags differ).
target_precompile_headers(vkvol_test_support PUBLIC <gtest/gtest.h> ${VKVOL_COMMON_HEADERS})

# CPU-only tests: no Vulkan device needed.
file(GLOB UNIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(vkvol_unit_tests ${UNIT_SOURCES})
target_link_libraries(vkvol_unit_tests PRIVATE vkvol_test_support GTest::gtest_main ZLIB::ZLIB
                      ${VTK_LIBRARIES} OpenEXR::OpenEXR PNG::PNG)
gtest_discover_tests(vkvol_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Vulkan tests on the default device (lavapipe in CI), validation on.
file(GLOB GPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/*.cpp)
add_executable(vkvol_gpu_tests ${GPU_SOURCES})
# Vulkan itself: the interop test is an application with its own instance and device.
target_link_libraries(vkvol_gpu_tests PRIVATE vkvol_test_support GTest::gtest_main Vulkan::Vulkan)
gtest_discover_tests(vkvol_gpu_tests PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60)

# Hard cases (degenerate geometry, extreme opacity, hostile data) on the default device, validation on.
file(GLOB STABILITY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stability/*.cpp)
add_executable(vkvol_stability_tests ${STABILITY_SOURCES})
target_link_libraries(vkvol_stability_tests PRIVATE vkvol_test_support GTest::gtest_main)
gtest_discover_tests(vkvol_stability_tests PROPERTIES LABELS stability DISCOVERY_TIMEOUT 60)

# The CLI, driven as a user would: exit codes, stderr, files left behind.
file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(vkvol_cli_tests ${CLI_SOURCES})
target_link_libraries(vkvol_cli_tests PRIVATE vkvol_test_support vkvol_cli GTest::gtest_main ZLIB::ZLIB nlohmann_json::nlohmann_json)
add_dependencies(vkvol_cli_tests vkvol)
if(TARGET vkvol_distributed)
  target_compile_definitions(vkvol_cli_tests PRIVATE VKVOL_HAVE_MPI=1)  # mpirun tests (distributed_test.cpp)
endif()
gtest_discover_tests(vkvol_cli_tests PROPERTIES LABELS cli DISCOVERY_TIMEOUT 60)

# Test files are long GoogleTest bodies whose run time is spent in the engine: at -O1 they compile
# in about 60 % of -O2's time (loaders_test.cpp 18.1 -> 10.6 s, GCC 12). Optimised builds only; the
# support library, which generates volumes and compares images, keeps the build's level.
foreach(binary vkvol_unit_tests vkvol_gpu_tests vkvol_stability_tests vkvol_cli_tests)
  target_compile_options(${binary} PRIVATE $<$<CONFIG:Release,RelWithDebInfo,MinSizeRel>:-O1>)
endforeach()

# Embedding: install into a staging prefix, then build and run apps/embed_example against it
# with find_package(vkvol), exactly as a downstream project would.
set(STAGE ${PROJECT_BINARY_DIR}/stage)
add_test(NAME embed.install COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${STAGE})
add_test(NAME embed.configure COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/apps/embed_example
         -B ${PROJECT_BINARY_DIR}/embed_example -G ${CMAKE_GENERATOR}
         -DCMAKE_PREFIX_PATH=${STAGE} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE})
add_test(NAME embed.build COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR}/embed_example)
add_test(NAME embed.run COMMAND ${PROJECT_BINARY_DIR}/embed_example/vkvol_embed_example
         ${PROJECT_BINARY_DIR}/embed_example/embedded.png)
set_tests_properties(embed.install PROPERTIES FIXTURES_SETUP embed_installed LABELS embed)
set_tests_properties(embed.configure PROPERTIES FIXTURES_REQUIRED embed_installed
                     FIXTURES_SETUP embed_configured LABELS embed)
set_tests_properties(embed.build PROPERTIES FIXTURES_REQUIRED embed_configured
                     FIXTURES_SETUP embed_built LABELS embed)
set_tests_properties(embed.run PROPERTIES FIXTURES_REQUIRED embed_built LABELS embed)

# Seed files for the loader fuzzers, written by the same writers the loader tests use
# (tools/sanitize.sh runs it before fuzzing).
add_executable(vkvol_fuzz_seeds fuzz/write_seeds.cpp)
target_link_libraries(vkvol_fuzz_seeds PRIVATE vkvol_test_support)

# The public API with random values (tests/fuzz/fuzz_api.cpp) on the engine of this build, fed by
# a seeded random driver (tools/sanitize.sh runs it in the ASan+UBSan build).
add_executable(vkvol_fuzz_api fuzz/fuzz_api.cpp fuzz/random_driver.cpp)
target_link_libraries(vkvol_fuzz_api PRIVATE vkvol::engine vkvol_warnings)

# libFuzzer targets for the parsers (Clang only; see docs/TESTING.md).
if(VKVOL_FUZZ)
  add_subdirectory(fuzz)
endif()
