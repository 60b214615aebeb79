# Google Benchmark microbenchmarks of the pipeline stages (issue 5): bench/micro.cpp, built when
# find_package(benchmark) finds libbenchmark-dev. Run: <build>/bench/facet_microbench
add_executable(facet_microbench micro.cpp)
# Stage functions are internal (src/pipeline/stages.h), so this links the layers directly.
target_include_directories(facet_microbench PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(facet_microbench PRIVATE facet_pipeline benchmark::benchmark Threads::Threads)

# facet against the seed renderer's every-pixel method (bench/seed_method.sh): the CPU backend's
# internal RasterMethod, which the public API does not offer.
add_executable(facet_seed_bench seed_method.cpp)
target_include_directories(facet_seed_bench PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(facet_seed_bench PRIVATE facet facet_pipeline Threads::Threads)
