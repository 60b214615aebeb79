# facet_reference: the llvmpipe oracle and benchmark peer (issue 3). OpenGL 3.3 core through EGL
# without a display; links facet for its loaders and image writers, and facet_shading for the
# shadow-map face plan (plan_shadow_map: matrices only, the depth passes and lookup are GL's).
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)

add_executable(facet_reference reference.cpp)
# Internal headers (scene/scene.h) are allowed here: the oracle reads facet's SceneData.
target_include_directories(facet_reference PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(facet_reference PRIVATE facet facet_shading facet_scene fmt::fmt glm::glm
                                              OpenGL::OpenGL OpenGL::EGL)
