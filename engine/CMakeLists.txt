# The engine library, vkvol::engine, built from one object library per layer (STYLE.md):
#
#   util ← scene ← slicing ← plan ← render ← engine
#   util ← io (scene)       util ← vk ← render      slicing ← reference
#
# Each layer compiles against an include root that holds only itself and the layers below it
# (a directory of links made here), so an upward include — slicing/ including render/, say — is a
# compile error, not a convention. VTK is linked into io only; Vulkan into vk and above.
set(VKVOL_LAYER_ROOTS ${CMAKE_CURRENT_BINARY_DIR}/layers)
# Public headers made at configure time (vkvol/version.h), installed beside the others.
set(VKVOL_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/include CACHE INTERNAL "")
configure_file(include/vkvol/version.h.in ${VKVOL_GENERATED_INCLUDE}/vkvol/version.h @ONLY)

# vkvol_layer(NAME [DEPENDS layer...] [LIBRARIES target...])
function(vkvol_layer name)
  cmake_parse_arguments(L "" "" "DEPENDS;LIBRARIES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(vkvol_layer_${name} OBJECT ${sources})
  # The include root: this layer and everything it may see, as links to the source folders.
  set(root ${VKVOL_LAYER_ROOTS}/${name})
  file(MAKE_DIRECTORY ${root})
  set(visible ${name})
  foreach(dep ${L_DEPENDS})
    list(APPEND visible ${dep})
    get_target_property(dep_visible vkvol_layer_${dep} VKVOL_VISIBLE_LAYERS)
    list(APPEND visible ${dep_visible})
  endforeach()
  list(REMOVE_DUPLICATES visible)
  foreach(layer ${visible})
    if(NOT EXISTS ${root}/${layer})
      file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer} ${root}/${layer} SYMBOLIC)
    endif()
  endforeach()
  set_target_properties(vkvol_layer_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON VKVOL_VISIBLE_LAYERS "${visible}")
  target_include_directories(vkvol_layer_${name} PRIVATE ${root} ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                    ${VKVOL_GENERATED_INCLUDE})
  target_compile_features(vkvol_layer_${name} PRIVATE cxx_std_20)
  target_link_libraries(vkvol_layer_${name} PRIVATE vkvol_warnings glm::glm ${L_LIBRARIES})
  set(precompiled ${VKVOL_COMMON_HEADERS})
  if("Vulkan::Vulkan" IN_LIST L_LIBRARIES)
    list(APPEND precompiled <vulkan/vulkan.h>)
  endif()
  target_precompile_headers(vkvol_layer_${name} PRIVATE ${precompiled})
  set(VKVOL_ENGINE_OBJECTS ${VKVOL_ENGINE_OBJECTS} $<TARGET_OBJECTS:vkvol_layer_${name}> PARENT_SCOPE)
endfunction()
define_property(TARGET PROPERTY VKVOL_VISIBLE_LAYERS BRIEF_DOCS "vkvol layers a layer may include"
                FULL_DOCS "The layer itself and every layer below it.")

vkvol_layer(util)
vkvol_layer(scene DEPENDS util LIBRARIES nlohmann_json::nlohmann_json Threads::Threads)
vkvol_layer(slicing DEPENDS scene)
vkvol_layer(io DEPENDS scene LIBRARIES OpenEXR::OpenEXR PNG::PNG ZLIB::ZLIB ${VTK_LIBRARIES})
vkvol_layer(reference DEPENDS slicing)
vkvol_layer(vk DEPENDS util LIBRARIES Vulkan::Vulkan)
vkvol_layer(plan DEPENDS slicing)
vkvol_layer(render DEPENDS plan vk LIBRARIES Vulkan::Vulkan vkvol_shaders)
vkvol_layer(engine DEPENDS render io reference LIBRARIES Vulkan::Vulkan vkvol_shaders)
# The structs shared with GLSL, seen by render and the engine that holds its techniques.
target_include_directories(vkvol_layer_render PRIVATE ${PROJECT_SOURCE_DIR}/shaders/shared)
target_include_directories(vkvol_layer_engine PRIVATE ${PROJECT_SOURCE_DIR}/shaders/shared)

add_library(vkvol_engine SHARED ${VKVOL_ENGINE_OBJECTS})
add_library(vkvol::engine ALIAS vkvol_engine)
set_target_properties(vkvol_engine PROPERTIES
  OUTPUT_NAME vkvol
  EXPORT_NAME engine
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_features(vkvol_engine PUBLIC cxx_std_20)
target_include_directories(vkvol_engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${VKVOL_GENERATED_INCLUDE}>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vkvol_engine
  PUBLIC glm::glm
  PRIVATE vkvol_shaders Vulkan::Vulkan nlohmann_json::nlohmann_json OpenEXR::OpenEXR PNG::PNG ZLIB::ZLIB
          Threads::Threads ${VTK_LIBRARIES})

# vkvol::distributed (vkvol/distributed.h): sort-last rendering on MPI, an optional component
# built where MPI is found.
# The C API from C++: MPI_CXX_SKIP_MPICXX leaves out the deprecated C++ bindings and their library.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_library(vkvol_distributed SHARED distributed/src/distributed.cpp distributed/src/radix_k.cpp)
  add_library(vkvol::distributed ALIAS vkvol_distributed)
  set_target_properties(vkvol_distributed PROPERTIES
    EXPORT_NAME distributed
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR})
  target_include_directories(vkvol_distributed
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/distributed/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(vkvol_distributed PUBLIC vkvol_engine MPI::MPI_CXX PRIVATE vkvol_warnings)
  set(VKVOL_HAVE_DISTRIBUTED ON CACHE INTERNAL "")
else()
  message(STATUS "MPI not found: vkvol::distributed and vkvol render --distributed are not built")
  set(VKVOL_HAVE_DISTRIBUTED OFF CACHE INTERNAL "")
endif()
