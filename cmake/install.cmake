# `cmake --install` (SPEC §10): include/facet/, libfacet.so, facetConfig.cmake for
# find_package(facet) and facet.pc for pkg-config. The library is the whole renderer; what it
# needs at run time it links itself (libspng, fmt, Highway, Embree), so a program needs only it.
include(CMakePackageConfigHelpers)

install(TARGETS facet_shared EXPORT facetTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_SOURCE_DIR}/include/facet/export.h ${CMAKE_SOURCE_DIR}/include/facet/facet.h
              ${CMAKE_SOURCE_DIR}/include/facet/image_file.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/facet)
install(EXPORT facetTargets NAMESPACE facet:: FILE facetTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facet)
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/facetConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/facetConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facet)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/facetConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/facetConfig.cmake ${CMAKE_BINARY_DIR}/facetConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/facet)
configure_file(${CMAKE_SOURCE_DIR}/cmake/facet.pc.in ${CMAKE_BINARY_DIR}/facet.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/facet.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
