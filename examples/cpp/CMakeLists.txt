# A program that uses senca as a library, built against an installed senca:
#   cmake --install build --prefix "$HOME/.local"
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH="$HOME/.local" && cmake --build build-example
#   ./build-example/teapots teapots.png
cmake_minimum_required(VERSION 3.22)
project(senca_example LANGUAGES CXX)

find_package(senca 0.1 CONFIG REQUIRED)
add_executable(teapots teapots.cpp)
target_compile_features(teapots PRIVATE cxx_std_20)
target_link_libraries(teapots PRIVATE senca::senca)
