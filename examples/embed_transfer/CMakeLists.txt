# A program that embeds sailtraj through its installed CMake package:
#   cmake -S examples/embed_transfer -B build-example -DCMAKE_PREFIX_PATH=<sailtraj prefix>
#   cmake --build build-example && build-example/embed_transfer
cmake_minimum_required(VERSION 3.25)
project(embed_transfer LANGUAGES CXX)
find_package(sailtraj 0.2 CONFIG REQUIRED)
add_executable(embed_transfer embed_transfer.cc)
target_link_libraries(embed_transfer PRIVATE sailtraj::sailtraj)
