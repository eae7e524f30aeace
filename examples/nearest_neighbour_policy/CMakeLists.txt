# An out-of-tree gambench policy plugin, built against the installed SDK:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<gambench prefix> && cmake --build build
#   gambench plugins --plugin-dir build
cmake_minimum_required(VERSION 3.25)
project(nearest_neighbour_policy LANGUAGES CXX)

find_package(gambench 0.1 REQUIRED)
gambench_add_plugin(nearest_neighbour SOURCES nearest_neighbour_policy.cpp)
