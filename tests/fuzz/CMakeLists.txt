# libFuzzer targets for every parser vkvol has. They compile the parser and loader sources directly
# (no Vulkan, no VTK), instrumented with -fsanitize=fuzzer,address,undefined. Clang only.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VKVOL_FUZZ needs Clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14)")
endif()

set(ENGINE_SRC ${PROJECT_SOURCE_DIR}/engine/src)
set(FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_library(vkvol_fuzz_parsers STATIC
  ${ENGINE_SRC}/util/errors.cpp ${ENGINE_SRC}/util/version.cpp ${ENGINE_SRC}/util/file_input.cpp ${ENGINE_SRC}/util/text.cpp ${ENGINE_SRC}/util/xml.cpp
  ${ENGINE_SRC}/scene/histogram.cpp ${ENGINE_SRC}/scene/presets.cpp ${ENGINE_SRC}/scene/transfer_import.cpp
  ${ENGINE_SRC}/scene/scene_file.cpp ${ENGINE_SRC}/scene/transfer_function.cpp ${ENGINE_SRC}/scene/visible_bounds.cpp
  ${ENGINE_SRC}/scene/render_settings.cpp ${ENGINE_SRC}/scene/camera.cpp ${ENGINE_SRC}/scene/volume.cpp ${ENGINE_SRC}/scene/volume_view.cpp
  ${ENGINE_SRC}/scene/demo_volumes.cpp ${ENGINE_SRC}/scene/light.cpp
  ${ENGINE_SRC}/io/raw_loader.cpp ${ENGINE_SRC}/io/loader_common.cpp ${ENGINE_SRC}/io/nrrd_header.cpp
  ${ENGINE_SRC}/io/payload.cpp ${ENGINE_SRC}/io/nrrd_loader.cpp ${ENGINE_SRC}/io/meta_image_loader.cpp
  ${ENGINE_SRC}/io/nifti_loader.cpp ${ENGINE_SRC}/io/legacy_vtk_loader.cpp ${ENGINE_SRC}/io/vti_loader.cpp)
target_include_directories(vkvol_fuzz_parsers PUBLIC ${PROJECT_SOURCE_DIR}/engine/include ${VKVOL_GENERATED_INCLUDE} ${ENGINE_SRC})
target_link_libraries(vkvol_fuzz_parsers PUBLIC glm::glm nlohmann_json::nlohmann_json ZLIB::ZLIB Threads::Threads)
target_compile_options(vkvol_fuzz_parsers PUBLIC ${FUZZ_FLAGS})

foreach(name scene_json tf_json tf_import raw_volume nrrd_header nrrd_volume meta_image vti legacy_vtk nifti)
  add_executable(vkvol_fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(vkvol_fuzz_${name} PRIVATE vkvol_fuzz_parsers)
  target_link_options(vkvol_fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
