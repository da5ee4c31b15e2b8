# The CLI. Everything but main() is a library of its own so tests can link the flag tables.
file(GLOB VKVOL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vkvol/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/vkvol/bench/*.cpp)
list(REMOVE_ITEM VKVOL_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/vkvol/main.cpp)
add_library(vkvol_cli STATIC ${VKVOL_CLI_SOURCES})
target_include_directories(vkvol_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/vkvol)
target_link_libraries(vkvol_cli PUBLIC vkvol::engine PRIVATE vkvol_warnings nlohmann_json::nlohmann_json)

add_executable(vkvol vkvol/main.cpp)
target_link_libraries(vkvol PRIVATE vkvol_cli vkvol::engine vkvol_warnings)
set_target_properties(vkvol PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS vkvol RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
