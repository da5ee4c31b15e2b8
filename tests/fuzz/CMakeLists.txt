# libFuzzer targets for every parser vkvol has, built beside the tests of the Clang sanitizer build
# (-DVKVOL_SANITIZE=address,undefined -DVKVOL_FUZZ=ON; tools/sanitize.sh). Clang only.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VKVOL_FUZZ needs Clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
endif()
if(NOT VKVOL_SANITIZE MATCHES "address")
  message(FATAL_ERROR "VKVOL_FUZZ needs the sanitizer build: add -DVKVOL_SANITIZE=address,undefined")
endif()

# The parsers are the util, scene and io layers' own objects, built once for the engine and the
# fuzzers alike. Their parser files get coverage instrumentation (coverage_allowlist.txt, less
# coverage_ignorelist.txt); in the other executables the ASan runtime answers its callbacks. A
# static archive links only the objects a fuzzer reaches, so none pulls in Vulkan or VTK.
set(allowlist ${CMAKE_CURRENT_SOURCE_DIR}/coverage_allowlist.txt)
set(ignorelist ${CMAKE_CURRENT_SOURCE_DIR}/coverage_ignorelist.txt)
set(COVERAGE_FLAGS -fsanitize=fuzzer-no-link -fsanitize-coverage-allowlist=${allowlist}
                   -fsanitize-coverage-ignorelist=${ignorelist})
foreach(layer util scene io)
  target_compile_options(vkvol_layer_${layer} PRIVATE ${COVERAGE_FLAGS})
  # An edited list rebuilds the files it instruments.
  get_target_property(sources vkvol_layer_${layer} SOURCES)
  set_source_files_properties(${sources} TARGET_DIRECTORY vkvol_layer_${layer}
                              PROPERTIES OBJECT_DEPENDS "${allowlist};${ignorelist}")
endforeach()
add_library(vkvol_fuzz_parsers STATIC $<TARGET_OBJECTS:vkvol_layer_util> $<TARGET_OBJECTS:vkvol_layer_scene>
                                      $<TARGET_OBJECTS:vkvol_layer_io>)
target_include_directories(vkvol_fuzz_parsers PUBLIC ${PROJECT_SOURCE_DIR}/engine/include ${VKVOL_GENERATED_INCLUDE}
                                                  ${PROJECT_SOURCE_DIR}/engine/src)
target_link_libraries(vkvol_fuzz_parsers PUBLIC glm::glm nlohmann_json::nlohmann_json ZLIB::ZLIB Threads::Threads)
target_compile_options(vkvol_fuzz_parsers PUBLIC ${COVERAGE_FLAGS})

foreach(name scene_json tf_json tf_import raw_volume nrrd_header nrrd_volume meta_image vti legacy_vtk nifti)
  add_executable(vkvol_fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(vkvol_fuzz_${name} PRIVATE vkvol_fuzz_parsers)
  target_link_options(vkvol_fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
