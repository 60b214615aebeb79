cmake_minimum_required(VERSION 3.25)
project(facet VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# SPEC §4: the transforms and setup that feed snapping must round identically everywhere.
add_compile_options(-Wall -Wextra -ffp-contract=off)

find_package(PkgConfig REQUIRED)
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(glm REQUIRED)
find_package(Threads REQUIRED)

# One library per layer of SPEC §6, so each can be built and tested on its own.
function(facet_layer name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${dir}/*.cpp)
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC glm::glm fmt::fmt ${ARGN})
endfunction()

facet_layer(facet_core core)
facet_layer(facet_io io facet_core PkgConfig::SPNG)
target_include_directories(facet_io PRIVATE /usr/include/stb)
facet_layer(facet_scene scene facet_io nlohmann_json::nlohmann_json)
facet_layer(facet_shading shading facet_scene)
# Exact `ray` shadows (SPEC §5) trace against an Embree BVH; without Embree they are refused.
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND)
  target_link_libraries(facet_shading PRIVATE embree)
endif()
target_compile_definitions(facet_shading PUBLIC FACET_HAVE_EMBREE=$<BOOL:${embree_FOUND}>)
facet_layer(facet_pipeline pipeline facet_shading)

# The public API (include/facet/) over the layers.
file(GLOB api_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/api/*.cpp)
add_library(facet STATIC ${api_sources})
target_include_directories(facet PUBLIC ${CMAKE_SOURCE_DIR}/include PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(facet PRIVATE facet_pipeline Threads::Threads)
target_compile_definitions(facet PRIVATE FACET_VERSION="${PROJECT_VERSION}"
                                         FACET_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

add_executable(facet_cli app/main.cpp)
set_target_properties(facet_cli PROPERTIES OUTPUT_NAME facet)
target_link_libraries(facet_cli PRIVATE facet fmt::fmt)
target_compile_definitions(facet_cli PRIVATE FACET_VERSION="${PROJECT_VERSION}")

add_executable(example_minimal examples/minimal.cpp)
target_link_libraries(example_minimal PRIVATE facet)

# The llvmpipe reference renderer (issue 3), on by default where EGL and OpenGL are found.
find_package(OpenGL QUIET COMPONENTS OpenGL EGL)
if(OpenGL_OpenGL_FOUND AND OpenGL_EGL_FOUND)
  set(facet_reference_default ON)
else()
  set(facet_reference_default OFF)
endif()
option(FACET_REFERENCE "build tools/reference (OpenGL on Mesa llvmpipe, via EGL)"
       ${facet_reference_default})
if(FACET_REFERENCE)
  add_subdirectory(tools/reference)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
