# Installs the two libraries with exported targets so that consumers can write
#   find_package(lpvbox REQUIRED)                     target_link_libraries(app PRIVATE lpvbox::lpvbox)
#   find_package(lpvbox REQUIRED COMPONENTS highway)  target_link_libraries(app PRIVATE lpvbox::highway)
# Each has its own export set, so that a core consumer needs none of the highway's dependencies
# (libpng).
include(CMakePackageConfigHelpers)

install(TARGETS lpvbox EXPORT lpvboxTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS lpvbox_highway EXPORT lpvboxHighwayTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/lpvbox DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/lpvbox/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lpvbox)

set(LPVBOX_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lpvbox)
install(EXPORT lpvboxTargets NAMESPACE lpvbox:: DESTINATION ${LPVBOX_CMAKE_DIR})
install(EXPORT lpvboxHighwayTargets NAMESPACE lpvbox:: DESTINATION ${LPVBOX_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/lpvboxConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/lpvboxConfig.cmake
                              INSTALL_DESTINATION ${LPVBOX_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lpvboxConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/lpvboxConfig.cmake ${PROJECT_BINARY_DIR}/lpvboxConfigVersion.cmake
        DESTINATION ${LPVBOX_CMAKE_DIR})

# The license (BSD-3-Clause) and the third-party licenses, in share/doc/lpvbox (issue 22).
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/THIRD-PARTY.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
