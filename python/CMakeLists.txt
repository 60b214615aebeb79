# facet's Python module (SPEC §10): facet._facet over the static layers, so that the wheel is
# one extension module beside python/facet/'s Python files, with type stubs made by nanobind.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
find_package(nanobind CONFIG REQUIRED)

nanobind_add_module(_facet NB_STATIC src/facet_module.cpp)
target_link_libraries(_facet PRIVATE facet)
install(TARGETS _facet LIBRARY DESTINATION facet COMPONENT python)
install(FILES facet/__init__.py facet/py.typed DESTINATION facet COMPONENT python)

nanobind_add_stub(_facet_stub MODULE _facet OUTPUT _facet.pyi PYTHON_PATH $<TARGET_FILE_DIR:_facet>
                  DEPENDS _facet)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_facet.pyi DESTINATION facet COMPONENT python)
