# The CLI. Everything but main() is a library of its own so tests can link the flag tables.
file(GLOB VKVOL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vkvol/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/vkvol/bench/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/vkvol/view/*.cpp)
list(REMOVE_ITEM VKVOL_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/vkvol/main.cpp)
add_library(vkvol_cli STATIC ${VKVOL_CLI_SOURCES})
target_include_directories(vkvol_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/vkvol)
target_link_libraries(vkvol_cli PUBLIC vkvol::engine PRIVATE vkvol_warnings nlohmann_json::nlohmann_json)
target_precompile_headers(vkvol_cli PRIVATE ${VKVOL_COMMON_HEADERS})
# The viewer's window (vkvol view): GLFW, the Vulkan swapchain and a Dear ImGui panel (Debian's
# libimgui-dev, a static library with its GLFW and Vulkan backends). Without them the viewer still
# replays offscreen, and a window is refused with a clear error.
find_package(glfw3 3.3 QUIET)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(IMGUI QUIET IMPORTED_TARGET imgui)
endif()
if(glfw3_FOUND AND IMGUI_FOUND)
  target_link_libraries(vkvol_cli PRIVATE glfw Vulkan::Vulkan PkgConfig::IMGUI)
  target_compile_definitions(vkvol_cli PRIVATE VKVOL_HAVE_WINDOW=1)
else()
  message(STATUS "GLFW or Dear ImGui not found: vkvol view is built without a window (offscreen replay only)")
endif()

if(TARGET vkvol_distributed)
  target_link_libraries(vkvol_cli PRIVATE vkvol::distributed)
  target_compile_definitions(vkvol_cli PRIVATE VKVOL_HAVE_MPI=1)
endif()

add_executable(vkvol vkvol/main.cpp)
target_link_libraries(vkvol PRIVATE vkvol_cli vkvol::engine vkvol_warnings)
set_target_properties(vkvol PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS vkvol RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
