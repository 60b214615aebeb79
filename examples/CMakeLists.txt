# The examples built against an installed facet, as a user's own project builds them:
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=<facet's install prefix>
# (facet's own build also builds minimal.cpp, against the tree, as example_minimal.)
cmake_minimum_required(VERSION 3.25)
project(facet_examples LANGUAGES CXX)
find_package(facet 0.1 REQUIRED)
add_executable(minimal minimal.cpp)
target_link_libraries(minimal PRIVATE facet::facet)
target_compile_features(minimal PRIVATE cxx_std_20)
