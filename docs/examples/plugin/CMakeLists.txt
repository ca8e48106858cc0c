# An out-of-tree planner plugin for uavsec, built against an installed uavsec:
#   cmake --install build --prefix ~/uavsec            (in uavsec's tree)
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=~/uavsec   (here)
#   cmake --build build
#   ~/uavsec/bin/uavsec run --plugin build/libnudge.so --planner nudge --out runs/nudge
cmake_minimum_required(VERSION 3.25)
project(nudge_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(uavsec 0.1 REQUIRED)

# MODULE: a library loaded at run time (dlopen), never linked against.
add_library(nudge MODULE nudge.cpp)
target_link_libraries(nudge PRIVATE uavsec::core)
