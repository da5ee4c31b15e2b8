# The CLI. Everything but main() is a library of its own so tests can link the flag tables.
file(GLOB VKVOL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vkvol/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/vkvol/bench/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/vkvol/view/*.cpp)
list(REMOVE_ITEM VKVOL_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/vkvol/main.cpp)
add_library(vkvol_cli STATIC ${VKVOL_CLI_SOURCES})
target_include_directories(vkvol_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/vkvol)
target_link_libraries(vkvol_cli PUBLIC vkvol::engine PRIVATE vkvol_warnings nlohmann_json::nlohmann_json)
# The viewer's window (vkvol view): GLFW and the Vulkan swapchain. Without GLFW the viewer still
# replays offscreen, and a window is refused with a clear error.
find_package(glfw3 3.3 QUIET)
if(glfw3_FOUND)
  target_link_libraries(vkvol_cli PRIVATE glfw Vulkan::Vulkan)
  target_compile_definitions(vkvol_cli PRIVATE VKVOL_HAVE_GLFW=1)
else()
  message(STATUS "GLFW not found: vkvol view is built without a window (offscreen replay only)")
endif()

add_executable(vkvol vkvol/main.cpp)
target_link_libraries(vkvol PRIVATE vkvol_cli vkvol::engine vkvol_warnings)
set_target_properties(vkvol PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS vkvol RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
