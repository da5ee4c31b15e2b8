# Renders a fixed set of frames through an installed vkvol and prints a hash of each image, so two
# builds (say, before and after a refactoring) can be compared bit for bit: tools/image_hashes.sh.
cmake_minimum_required(VERSION 3.25)
project(vkvol_image_hashes LANGUAGES CXX)
find_package(vkvol REQUIRED)
set(VKVOL_SOURCE "" CACHE PATH "The vkvol source tree whose test volumes and scenes to use")
add_executable(vkvol_image_hashes main.cpp ${VKVOL_SOURCE}/tests/support/test_volumes.cpp)
target_include_directories(vkvol_image_hashes PRIVATE ${VKVOL_SOURCE}/tests/support)
target_link_libraries(vkvol_image_hashes PRIVATE vkvol::engine)
target_compile_features(vkvol_image_hashes PRIVATE cxx_std_20)
