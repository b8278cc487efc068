# FindCSDP: the CSDP semidefinite-programming library (Debian: libsdp-dev), which ships no CMake
# or pkg-config file.
#
# Creates the imported target CSDP::CSDP (include directory, libsdp, and what libsdp needs at
# link time: LAPACK, BLAS, libm) and sets CSDP_FOUND, CSDP_INCLUDE_DIR, CSDP_LIBRARY and
# CSDP_VERSION (from dpkg when available, otherwise "unknown": CSDP's headers carry no version).
find_path(CSDP_INCLUDE_DIR NAMES csdp/declarations.h)
find_library(CSDP_LIBRARY NAMES sdp)

set(CSDP_VERSION "unknown")
find_program(CSDP_DPKG_QUERY dpkg-query)
mark_as_advanced(CSDP_DPKG_QUERY)
if(CSDP_DPKG_QUERY)
  execute_process(COMMAND ${CSDP_DPKG_QUERY} -W -f=\${Version} libsdp-dev
                  OUTPUT_VARIABLE csdp_package_version RESULT_VARIABLE csdp_dpkg_result
                  ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(csdp_dpkg_result EQUAL 0 AND csdp_package_version MATCHES "^([0-9]+(\\.[0-9]+)*)")
    set(CSDP_VERSION "${CMAKE_MATCH_1}")
  endif()
endif()

# libsdp is C built against the reference LAPACK/BLAS; a static libsdp.a needs them explicitly.
set(csdp_lapack_quiet)
if(CSDP_FIND_QUIETLY)
  set(csdp_lapack_quiet QUIET)
endif()
find_package(LAPACK ${csdp_lapack_quiet})

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CSDP REQUIRED_VARS CSDP_LIBRARY CSDP_INCLUDE_DIR LAPACK_FOUND
                                  VERSION_VAR CSDP_VERSION)
mark_as_advanced(CSDP_INCLUDE_DIR CSDP_LIBRARY)

if(CSDP_FOUND AND NOT TARGET CSDP::CSDP)
  add_library(CSDP::CSDP UNKNOWN IMPORTED)
  set_target_properties(CSDP::CSDP PROPERTIES
    IMPORTED_LOCATION "${CSDP_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${CSDP_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "LAPACK::LAPACK;m")
endif()
