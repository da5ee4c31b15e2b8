add_executable(vkvol vkvol/main.cpp vkvol/cli_options.cpp)
target_link_libraries(vkvol PRIVATE vkvol::engine vkvol_warnings)
set_target_properties(vkvol PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS vkvol RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
