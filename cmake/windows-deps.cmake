# Dependencies of the Windows build. Debian packages no Windows builds of libspng, zlib, SDL2,
# Embree or Highway's library, so this build uses only the header-only libraries (glm,
# nlohmann-json, CLI11, fmt with FMT_HEADER_ONLY, stb) from the host's /usr/include. They are
# reached through links to just their folders: adding /usr/include itself would let glibc's
# headers shadow MinGW's.
set(host_headers ${CMAKE_BINARY_DIR}/host-headers)
file(MAKE_DIRECTORY ${host_headers})
foreach(folder glm fmt nlohmann CLI stb hwy)
  if(NOT EXISTS /usr/include/${folder})
    message(FATAL_ERROR "/usr/include/${folder} is missing: run scripts/install-deps.sh")
  endif()
  if(NOT EXISTS ${host_headers}/${folder})
    file(CREATE_LINK /usr/include/${folder} ${host_headers}/${folder} SYMBOLIC)
  endif()
endforeach()

add_library(facet_host_headers INTERFACE)
target_include_directories(facet_host_headers SYSTEM INTERFACE ${host_headers})
add_library(glm::glm ALIAS facet_host_headers)
add_library(nlohmann_json::nlohmann_json ALIAS facet_host_headers)
add_library(facet_fmt_header_only INTERFACE)
target_compile_definitions(facet_fmt_header_only INTERFACE FMT_HEADER_ONLY)
target_link_libraries(facet_fmt_header_only INTERFACE facet_host_headers)
add_library(fmt::fmt ALIAS facet_fmt_header_only)
set(FACET_STB_INCLUDE ${host_headers}/stb)
set(FACET_PNG_LIBRARY "")  # PNG through stb: src/io/png_win32.cpp

# Highway without its library (no Windows build of libhwy): only the static target is compiled,
# so HWY_DYNAMIC_DISPATCH becomes a direct call and needs no CPU detection from libhwy. That
# target is SSE4: PITFALLS.md, MinGW misaligns AVX stack spills (GCC bug 54412).
# src/platform/hwy_static_targets.cpp stands in for the one libhwy function that is still called.
add_library(facet_hwy_static STATIC ${CMAKE_SOURCE_DIR}/src/platform/hwy_static_targets.cpp)
target_compile_definitions(facet_hwy_static PUBLIC HWY_COMPILE_ONLY_STATIC=1
                           "HWY_DISABLED_TARGETS=(HWY_AVX2|HWY_AVX3|HWY_AVX3_DL)")
target_compile_options(facet_hwy_static PUBLIC -msse4.2 -mpclmul -maes)
target_link_libraries(facet_hwy_static PUBLIC facet_host_headers)
add_library(hwy::hwy ALIAS facet_hwy_static)
