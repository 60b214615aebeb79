cmake_minimum_required(VERSION 3.25)
project(facet VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Every layer goes into libfacet.so and the Python module as well as into the executables, and
# exports nothing but include/facet/'s FACET_API declarations.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
include(GNUInstallDirs)

# What a build makes besides the library: the Python module's build (pyproject.toml) turns the
# rest off.
option(FACET_TOOLS "build the CLI, the viewer, the examples, the reference, benchmarks and tests"
       ON)

# SPEC §4: the transforms and setup that feed snapping must round identically everywhere.
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>
                    $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)

# libFuzzer targets (fuzz/, issue 7): clang only, in a build folder of their own (fuzz/run.sh).
# Everything is then built with ASan + UBSan and libFuzzer's coverage instrumentation.
option(FACET_FUZZ "build the libFuzzer targets in fuzz/ (needs clang)" OFF)
if(FACET_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

if(WIN32)
  # The MinGW-w64 cross build (cmake/mingw-w64.cmake): header-only libraries only, libspng
  # replaced by stb (src/io/png_win32.cpp). See cmake/windows-deps.cmake.
  include(cmake/windows-deps.cmake)
else()
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
  find_package(fmt REQUIRED)
  find_package(nlohmann_json 3.11 REQUIRED)
  find_package(glm REQUIRED)
  set(FACET_PNG_LIBRARY PkgConfig::SPNG)
  set(FACET_STB_INCLUDE /usr/include/stb)
endif()
find_package(Threads REQUIRED)

# One library per layer of SPEC §6, so each can be built and tested on its own.
function(facet_layer name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${dir}/*.cpp)
  # *_win32.cpp files belong to the Windows build only, where io/png_win32.cpp replaces io/png.cpp.
  if(WIN32)
    list(FILTER sources EXCLUDE REGEX "/io/png\\.cpp$")
  else()
    list(FILTER sources EXCLUDE REGEX "_win32\\.cpp$")
  endif()
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC glm::glm fmt::fmt ${ARGN})
endfunction()

facet_layer(facet_core core)
facet_layer(facet_io io facet_core ${FACET_PNG_LIBRARY})
target_include_directories(facet_io PRIVATE ${FACET_STB_INCLUDE})
# stb_image 2.27 shifts a zero by 32 bits in stbi__grow_buffer_unsafe once a marker has cut a
# JPEG scan short (its code_bits goes negative; 2.28 stops decoding there instead). The result
# is 0 either way, but it is undefined behaviour, so the shift check is off for the file that
# compiles stb (fuzz/regressions/stb/ keeps the input); every other check stays on. (The finer
# -fno-sanitize=shift-exponent is ignored by GCC 12.)
set_source_files_properties(src/io/stb_image.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=shift)
facet_layer(facet_scene scene facet_io nlohmann_json::nlohmann_json)
facet_layer(facet_shading shading facet_scene)
# Exact `ray` shadows (SPEC §5) trace against an Embree BVH; without Embree they are refused.
find_package(embree 3 CONFIG QUIET)
if(embree_FOUND)
  target_link_libraries(facet_shading PRIVATE embree)
endif()
target_compile_definitions(facet_shading PUBLIC FACET_HAVE_EMBREE=$<BOOL:${embree_FOUND}>)
# SIMD kernels are written once with Google Highway and dispatched at run time (SPEC §7).
if(NOT WIN32)  # the Windows build defines hwy::hwy header-only (cmake/windows-deps.cmake)
  find_package(hwy REQUIRED)
endif()
facet_layer(facet_pipeline pipeline facet_shading hwy::hwy)

# The CUDA backend (src/cuda/, issue 8): built wherever nvcc is found, unless -DFACET_CUDA=OFF.
# sm_90 code plus its PTX, so that newer GPUs JIT it. --fmad=false keeps every multiply and add
# separately rounded, as -ffp-contract=off does for the CPU, so the shared FACET_HD maths (snapping
# above all) gives the CPU's bits. The binary runs without a GPU or driver (cudart is static).
include(CheckLanguage)
if(NOT WIN32 AND NOT FACET_FUZZ)
  check_language(CUDA)
endif()
if(CMAKE_CUDA_COMPILER)
  set(facet_cuda_default ON)
else()
  set(facet_cuda_default OFF)
endif()
option(FACET_CUDA "build the CUDA backend (needs nvcc)" ${facet_cuda_default})
if(FACET_CUDA)
  set(CMAKE_CUDA_HOST_COMPILER ${CMAKE_CXX_COMPILER})
  set(CMAKE_CUDA_ARCHITECTURES 90)
  enable_language(CUDA)
  # CMake 3.25 knows no C++20 dialect flag for nvcc; CUDA 12+ takes -std=c++20.
  set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION -std=c++20)
  set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION -std=c++20)
  set(CMAKE_CUDA_STANDARD 20)
  set(CMAKE_CUDA_STANDARD_REQUIRED ON)
  # Debian's glm and fmt targets name /usr/include; as -isystem it would hide libstdc++'s
  # #include_next <math.h> from nvcc. It is searched anyway.
  list(APPEND CMAKE_CUDA_IMPLICIT_INCLUDE_DIRECTORIES /usr/include)
  find_package(CUDAToolkit REQUIRED)
  file(GLOB cuda_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cuda/*.cu)
  add_library(facet_cuda STATIC ${cuda_sources})
  target_include_directories(facet_cuda PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
  # 20012: glm 0.9.9's own headers warn about __host__ __device__ defaulted members.
  target_compile_options(facet_cuda PRIVATE --expt-relaxed-constexpr --extended-lambda --fmad=false
                                            -diag-suppress=20012 -Xcompiler=-Wall,-Wextra)
  target_link_libraries(facet_cuda PUBLIC facet_pipeline CUDA::cudart_static)
else()
  # The same entry points, saying that the backend is not compiled in.
  add_library(facet_cuda STATIC src/cuda/cuda_absent.cpp)
  target_include_directories(facet_cuda PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(facet_cuda PUBLIC facet_pipeline)
endif()

# The public API (include/facet/) over the layers: compiled once, into the static `facet` that
# facet's own programs link, and into libfacet.so (`facet_shared`, facet::facet once installed).
file(GLOB api_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/api/*.cpp)
add_library(facet_api OBJECT ${api_sources})
target_include_directories(facet_api PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                                     PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(facet_api PRIVATE facet_pipeline facet_cuda Threads::Threads)
target_compile_definitions(facet_api PRIVATE FACET_VERSION="${PROJECT_VERSION}"
                                             FACET_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
add_library(facet STATIC $<TARGET_OBJECTS:facet_api>)
target_include_directories(facet PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(facet PRIVATE facet_pipeline facet_cuda Threads::Threads)
# (A wheel's build, under scikit-build-core, needs only the Python module.)
if(NOT WIN32 AND NOT SKBUILD)
  add_library(facet_shared SHARED $<TARGET_OBJECTS:facet_api>)
  target_include_directories(facet_shared
                             PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(facet_shared PRIVATE facet_pipeline facet_cuda Threads::Threads)
  set_target_properties(facet_shared PROPERTIES OUTPUT_NAME facet EXPORT_NAME facet
                                                VERSION ${PROJECT_VERSION} SOVERSION 0)
  # Nothing of the static layers but what the API reaches, and no undefined symbol left over.
  target_link_options(facet_shared PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL)
  include(cmake/install.cmake)
endif()

if(FACET_TOOLS)
# The viewer (SPEC §8, include/facet/viewer.h): SDL2 where it is found, the native GDI window on
# Windows; without either, `facet view` says so and exits 2. All platform code is in the
# presenter files; the rest of src/present/ is portable.
if(WIN32)
  set(SDL2_FOUND FALSE)  # Debian packages no Windows SDL2
else()
  find_package(SDL2 CONFIG QUIET)
endif()
if(SDL2_FOUND OR WIN32)
  set(present_sources src/present/camera_controller.cpp src/present/text_overlay.cpp
                      src/present/viewer.cpp)
  if(SDL2_FOUND)
    list(APPEND present_sources src/present/sdl_module.cpp)
  endif()
  if(WIN32)
    list(APPEND present_sources src/present/gdi_presenter.cpp)
  endif()
  add_library(facet_present STATIC ${present_sources})
  target_include_directories(facet_present PUBLIC ${CMAKE_SOURCE_DIR}/include
                             PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_include_directories(facet_present SYSTEM PRIVATE ${FACET_STB_INCLUDE})  # stb_easy_font
  target_link_libraries(facet_present PUBLIC facet PRIVATE facet_pipeline Threads::Threads)
  target_compile_definitions(facet_present PRIVATE FACET_HAVE_SDL2=$<BOOL:${SDL2_FOUND}>
                                                   FACET_HAVE_GDI=$<BOOL:${WIN32}>)
  if(SDL2_FOUND)
    # SDL2 lives in a module of its own beside the executable, opened by `facet view` alone
    # (SPEC §10: rendering loads no window-system library).
    add_library(facet_sdl MODULE src/present/sdl_presenter.cpp)
    target_include_directories(facet_sdl PRIVATE ${CMAKE_SOURCE_DIR}/include ${CMAKE_SOURCE_DIR}/src)
    target_link_libraries(facet_sdl PRIVATE SDL2::SDL2)
    set_target_properties(facet_sdl PROPERTIES CXX_VISIBILITY_PRESET hidden
                                               LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
    target_compile_definitions(facet_present PRIVATE
                               FACET_SDL_MODULE="$<TARGET_FILE_NAME:facet_sdl>")
    target_link_libraries(facet_present PRIVATE ${CMAKE_DL_LIBS})
    add_dependencies(facet_present facet_sdl)
  endif()
  if(WIN32)
    target_link_libraries(facet_present PRIVATE gdi32 user32)
  endif()
  set(FACET_VIEWER ON)
else()
  set(FACET_VIEWER OFF)
  message(STATUS "facet view: no SDL2 found (libsdl2-dev), the viewer is left out")
endif()

add_executable(facet_cli app/main.cpp)
set_target_properties(facet_cli PROPERTIES OUTPUT_NAME facet)
target_link_libraries(facet_cli PRIVATE facet fmt::fmt)
if(WIN32)
  target_link_libraries(facet_cli PRIVATE facet_host_headers)  # CLI11
endif()
target_compile_definitions(facet_cli PRIVATE FACET_VERSION="${PROJECT_VERSION}")
if(FACET_VIEWER)
  target_link_libraries(facet_cli PRIVATE facet_present)
  target_compile_definitions(facet_cli PRIVATE FACET_HAVE_VIEWER=1)
endif()

add_executable(example_minimal examples/minimal.cpp)
target_link_libraries(example_minimal PRIVATE facet)

add_subdirectory(fuzz)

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

# Microbenchmarks (issue 5): bench/micro.cpp with Google Benchmark, where it is installed.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
endif()

# The Python module (python/, SPEC §10), built by `pip install .` through scikit-build-core.
option(FACET_PYTHON "build the Python module (needs nanobind)" OFF)
if(FACET_PYTHON)
  add_subdirectory(python)
endif()
