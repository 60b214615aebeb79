find_package(GTest REQUIRED)
include(GoogleTest)

# FACET_ASSETS points the tests at ../shared/assets; tests that need it skip when it is absent,
# unless FACET_REQUIRE_ASSETS=1 (set by .ci/run), when they fail instead.
get_filename_component(FACET_SHARED ${CMAKE_SOURCE_DIR}/../shared ABSOLUTE)

# One test binary per layer, so each layer's tests build without the others.
function(facet_tests name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_executable(${name} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE FACET_SHARED_DIR="${FACET_SHARED}"
                                             FACET_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

facet_tests(test_io io facet_io)
facet_tests(test_scene scene facet_scene)
facet_tests(test_pipeline pipeline facet_pipeline facet)
facet_tests(test_cli cli facet nlohmann_json::nlohmann_json)
add_dependencies(test_cli facet_cli)
