# The vkvol Python package: the native module _vkvol on the installed vkvol engine, its type stubs,
# and the engine library itself, so the wheel runs wherever it is installed.
cmake_minimum_required(VERSION 3.21)
project(vkvol_python LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The engine installed by `cmake --install build --prefix build/stage` (README) is found without
# telling; any other prefix goes in CMAKE_PREFIX_PATH.
find_package(vkvol CONFIG REQUIRED HINTS ${CMAKE_CURRENT_SOURCE_DIR}/../build/stage)
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT COMMAND_ERROR_IS_FATAL ANY)
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_vkvol NB_STATIC src/module.cpp src/errors.cpp src/volume_object.cpp)
target_link_libraries(_vkvol PRIVATE vkvol::engine)
# The engine library is installed beside the module.
set_target_properties(_vkvol PROPERTIES INSTALL_RPATH "$ORIGIN")

nanobind_add_stub(_vkvol_stub MODULE _vkvol OUTPUT _vkvol.pyi PYTHON_PATH $<TARGET_FILE_DIR:_vkvol> DEPENDS _vkvol)

install(TARGETS _vkvol LIBRARY DESTINATION vkvol)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_vkvol.pyi DESTINATION vkvol)
install(FILES $<TARGET_FILE:vkvol::engine> DESTINATION vkvol RENAME libvkvol.so.${vkvol_VERSION_MAJOR})
