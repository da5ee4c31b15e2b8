# The engine library, vkvol::engine. Each subdirectory of src/ is one layer (see STYLE.md);
# VTK is linked privately and included only under src/io/.
file(GLOB VKVOL_ENGINE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/util/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/vk/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/slicing/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/render/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/scene/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/io/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/reference/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/planning/*.cpp)

add_library(vkvol_engine SHARED ${VKVOL_ENGINE_SOURCES})
add_library(vkvol::engine ALIAS vkvol_engine)
set_target_properties(vkvol_engine PROPERTIES
  OUTPUT_NAME vkvol
  EXPORT_NAME engine
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_features(vkvol_engine PUBLIC cxx_std_20)
target_include_directories(vkvol_engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/shaders/shared)
target_compile_definitions(vkvol_engine
  PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS
  PRIVATE VKVOL_VERSION="${PROJECT_VERSION}")
target_link_libraries(vkvol_engine
  PUBLIC glm::glm
  PRIVATE vkvol_warnings vkvol_shaders Vulkan::Vulkan nlohmann_json::nlohmann_json
          OpenEXR::OpenEXR PNG::PNG ZLIB::ZLIB Threads::Threads ${VTK_LIBRARIES})
