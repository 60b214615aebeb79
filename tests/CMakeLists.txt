find_package(GTest REQUIRED)
include(GoogleTest)

# FACET_ASSETS points the tests at ../shared/assets; tests that need it skip when it is absent,
# unless FACET_REQUIRE_ASSETS=1 (set by .ci/run), when they fail instead.
get_filename_component(FACET_SHARED ${CMAKE_SOURCE_DIR}/../shared ABSOLUTE)

# One test binary per layer, so each layer's tests build without the others.
# SERIAL: its tests run alone (CTest's RUN_SERIAL).
function(facet_tests name dir)
  cmake_parse_arguments(PARSE_ARGV 2 arg "SERIAL" "" "")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_executable(${name} ${sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${arg_UNPARSED_ARGUMENTS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE FACET_SHARED_DIR="${FACET_SHARED}"
                                             FACET_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(arg_SERIAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# test_io builds PNGs and test_hostile deflates its decompression bombs.
find_package(ZLIB REQUIRED)
facet_tests(test_io io facet_io ZLIB::ZLIB)
facet_tests(test_scene scene facet_scene)
# Each loader's CPU time against ten times its input (issue 21), alone: another test's load on
# the shared cache would shift a ratio.
facet_tests(test_scaling scaling facet_scene SERIAL)
facet_tests(test_shading shading facet_shading hwy::hwy)
facet_tests(test_pipeline pipeline facet_pipeline facet)
# SPEC §10's outputs, cameras and scene building (issue 18), through the public API alone.
facet_tests(test_api api facet)
# SPEC §2's defaults for bare models (issue 16): framing, the light rig, warnings, through the API.
facet_tests(test_defaults defaults facet)
# The binaries whose tests bound work by the memory it allocates (support/allocation_counter.h).
foreach(counted test_io test_pipeline)
  target_sources(${counted} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/allocation_counter.cpp)
endforeach()
facet_tests(test_cli cli facet facet_io nlohmann_json::nlohmann_json ZLIB::ZLIB)
add_dependencies(test_cli facet_cli)
# The fuzz targets' kept inputs (fuzz/corpus, fuzz/regressions) through their entry points.
facet_tests(test_fuzz fuzz facet_fuzz_entries)
target_compile_definitions(test_fuzz PRIVATE FACET_FUZZ_DIR="${CMAKE_SOURCE_DIR}/fuzz")

# Golden images against the llvmpipe reference, where it is built (tools/reference).
if(TARGET facet_reference)
  add_subdirectory(golden)
endif()

# The viewer (issue 6). test_present: its platform-independent parts, no window needed. The
# window tests drive `facet view` under a private Xvfb with xdotool and capture it with
# ImageMagick's import; viewer_wine runs the cross-built facet.exe (preset "windows") under
# Wine. Each skips (77) where a tool or facet.exe is missing, unless FACET_REQUIRE_WINDOW_TESTS=1
# (.ci/run), when it fails instead.
if(FACET_VIEWER)
  facet_tests(test_present present facet_present facet_pipeline)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(FACET_WINDOWS_EXE ${CMAKE_SOURCE_DIR}/build/windows/facet.exe
      CACHE FILEPATH "facet.exe of the Windows build, for the viewer_wine test")
  set(viewer_dir ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
  add_test(NAME viewer_usage COMMAND Python3::Interpreter ${viewer_dir}/test_view_usage.py
                                     $<TARGET_FILE:facet_cli>)
  add_test(NAME viewer_keys COMMAND Python3::Interpreter ${viewer_dir}/test_view_keys.py
                                    $<TARGET_FILE:facet_cli> ${CMAKE_CURRENT_BINARY_DIR}/viewer_keys)
  add_test(NAME viewer_matches_render
           COMMAND Python3::Interpreter ${viewer_dir}/test_view_matches_render.py
                   $<TARGET_FILE:facet_cli> ${CMAKE_CURRENT_BINARY_DIR}/viewer_matches_render)
  add_test(NAME viewer_wine COMMAND Python3::Interpreter ${viewer_dir}/test_view_wine.py
                                    $<TARGET_FILE:facet_cli> ${FACET_WINDOWS_EXE}
                                    ${CMAKE_CURRENT_BINARY_DIR}/viewer_wine)
  # Issue 21: the Windows build's CLI under Wine renders every golden scene (all of them: none
  # needs the ray shadows it lacks) as the Linux build does, both on SSE4, PSNR >= 50 dB.
  if(TARGET facet_reference)
    add_test(NAME golden_wine
             COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/golden/run_golden.py --all
                     --wine ${FACET_WINDOWS_EXE} --facet $<TARGET_FILE:facet_cli>
                     --reference $<TARGET_FILE:facet_reference> --shared ${FACET_SHARED}
                     --out ${CMAKE_CURRENT_BINARY_DIR}/golden_wine)
  endif()
  # The window tests time key presses: keep other tests' load off them; Wine is slow to start.
  set_tests_properties(viewer_keys viewer_matches_render viewer_wine PROPERTIES
                       SKIP_RETURN_CODE 77 RUN_SERIAL TRUE TIMEOUT 600)
  if(TEST golden_wine)
    set_tests_properties(golden_wine PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
  endif()
  add_dependencies(test_present facet_cli)
endif()

# Issue 18: the installed C++ package (cmake --install, find_package, pkg-config).
if(TARGET facet_shared)
  add_test(NAME package_install
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package_install)
  set_tests_properties(package_install PROPERTIES TIMEOUT 300)
endif()
