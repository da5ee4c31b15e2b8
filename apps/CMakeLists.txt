# The CLI. Option parsing is a library of its own so tests can link it without main().
add_library(vkvol_cli_options STATIC vkvol/cli_options.cpp)
target_include_directories(vkvol_cli_options PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/vkvol)
target_link_libraries(vkvol_cli_options PUBLIC vkvol::engine PRIVATE vkvol_warnings)

add_executable(vkvol vkvol/main.cpp vkvol/switching_report.cpp vkvol/bench.cpp)
target_link_libraries(vkvol PRIVATE vkvol_cli_options vkvol::engine vkvol_warnings)
set_target_properties(vkvol PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS vkvol RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
