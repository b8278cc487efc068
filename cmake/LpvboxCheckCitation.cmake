# ctest citation_metadata (issue 22): CITATION.cff's version is project()'s, and its license is
# the one of LICENSE.   cmake -DCITATION=CITATION.cff -DVERSION=X.Y.Z -P LpvboxCheckCitation.cmake
file(STRINGS "${CITATION}" cff_version REGEX "^version:")
file(STRINGS "${CITATION}" cff_license REGEX "^license:")
file(STRINGS "${CITATION}" cff_format REGEX "^cff-version:")
if(NOT cff_format STREQUAL "cff-version: 1.2.0")
  message(FATAL_ERROR "${CITATION}: expected 'cff-version: 1.2.0', got '${cff_format}'")
endif()
if(NOT cff_version STREQUAL "version: ${VERSION}")
  message(FATAL_ERROR "${CITATION}: '${cff_version}', but project(lpvbox VERSION ${VERSION}) in "
                      "CMakeLists.txt: update CITATION.cff's version")
endif()
if(NOT cff_license STREQUAL "license: BSD-3-Clause")
  message(FATAL_ERROR "${CITATION}: expected 'license: BSD-3-Clause', got '${cff_license}'")
endif()
message(STATUS "${CITATION}: version ${VERSION}, BSD-3-Clause")
