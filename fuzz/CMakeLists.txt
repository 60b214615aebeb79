# Fuzz targets (issue 7). The entry points (fuzz_targets.h) are a library in every build, so that
# tests/fuzz replays the corpus and the regression inputs through them; with FACET_FUZZ=ON (clang,
# see fuzz/run.sh) each also becomes a libFuzzer executable, fuzz_<target>.
add_library(facet_fuzz_entries STATIC fuzz_support.cpp fuzz_loaders.cpp fuzz_pipeline.cpp)
target_include_directories(facet_fuzz_entries PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(facet_fuzz_entries PUBLIC facet_pipeline)

if(FACET_FUZZ)
  set(fuzz_targets obj ply stl mtl tga png stb scene sandbox pipeline)
  foreach(target ${fuzz_targets})
    add_executable(fuzz_${target} libfuzzer_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE FACET_FUZZ_ENTRY=${target})
    target_link_libraries(fuzz_${target} PRIVATE facet_fuzz_entries Threads::Threads)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    list(APPEND fuzz_executables fuzz_${target})
  endforeach()
  add_custom_target(fuzzers DEPENDS ${fuzz_executables})
endif()
