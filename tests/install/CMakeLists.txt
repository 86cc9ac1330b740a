# A CMake application using an installed GSPH: cmake -DGSPH_ROOT=<gsph prefix> (or -DCMAKE_PREFIX_PATH=<gsph prefix>); C++ only
cmake_minimum_required(VERSION 3.18)
project(gsph_app LANGUAGES CXX)
find_package(GSPH REQUIRED)
add_executable(app app.cpp)
target_link_libraries(app PRIVATE GSPH::gsph)
