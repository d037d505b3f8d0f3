# The C examples against an installed postcapture (cmake --install, or the wheel's
# copy in site-packages/postcapture):
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build/examples
cmake_minimum_required(VERSION 3.20)
project(postcapture_examples LANGUAGES C)

find_package(postcapture CONFIG REQUIRED)
add_executable(pd_loop pd_loop.c)
target_link_libraries(pd_loop PRIVATE postcapture::postcapture m)
