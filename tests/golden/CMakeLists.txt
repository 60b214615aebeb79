# Golden-image tests (issue 3): run_golden.py renders each scene of golden_scenes.json with facet
# and with the llvmpipe reference (live: llvmpipe is deterministic, and facet's own output is
# never the expected answer) and compares them with that scene's stated tolerances. One CTest
# test per scene, so CTest runs them in parallel and reports each; a scene that needs
# ../shared/assets exits 77 (skipped) without it, unless FACET_REQUIRE_ASSETS=1.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

set(golden_list_file ${CMAKE_CURRENT_SOURCE_DIR}/golden_scenes.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${golden_list_file})
file(READ ${golden_list_file} golden_list)
string(JSON golden_count LENGTH "${golden_list}" tests)
math(EXPR golden_last "${golden_count} - 1")
foreach(i RANGE ${golden_last})
  string(JSON name GET "${golden_list}" tests ${i} name)
  add_test(NAME golden.${name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_golden.py
                   --facet $<TARGET_FILE:facet_cli> --reference $<TARGET_FILE:facet_reference>
                   --shared ${FACET_SHARED} --out ${CMAKE_BINARY_DIR}/golden --name ${name})
  set_tests_properties(golden.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS golden)
  # Issue 8: the same scene through the CUDA backend against the CPU backend; skipped (77) where
  # no GPU is usable, which is everywhere but tools/gpu-check.sh's machine.
  if(FACET_CUDA)
    add_test(NAME cuda.${name}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_golden.py --cuda
                     --facet $<TARGET_FILE:facet_cli> --reference $<TARGET_FILE:facet_reference>
                     --shared ${FACET_SHARED} --out ${CMAKE_BINARY_DIR}/golden --name ${name})
    set_tests_properties(cuda.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS cuda)
  endif()
endforeach()
# The thresholds' own test: deliberately wrong renders of golden scenes must all fail them.
add_test(NAME golden_mutations
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mutations.py
                 --facet $<TARGET_FILE:facet_cli> --reference $<TARGET_FILE:facet_reference>
                 --shared ${FACET_SHARED} --out ${CMAKE_BINARY_DIR}/golden_mutations)
set_tests_properties(golden_mutations PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 LABELS mutation)
