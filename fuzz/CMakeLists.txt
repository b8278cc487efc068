# libFuzzer targets (LPVBOX_BUILD_FUZZERS=ON, clang only; the `fuzz` preset builds them alone, the
# `asan` preset with the sanitised tests, which CI runs).
#
# The fuzz target is compiled and linked with -fsanitize=fuzzer,address,undefined. The library it
# exercises must be instrumented too (coverage for libFuzzer, ASan, UBSan): the `fuzz` preset puts
# -fsanitize=fuzzer-no-link,address,undefined in CMAKE_CXX_FLAGS; when a build configured by hand
# lacks it, it is added to the lpvbox target here.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LPVBOX_BUILD_FUZZERS needs clang (libFuzzer), got ${CMAKE_CXX_COMPILER_ID} "
                      "${CMAKE_CXX_COMPILER}: configure with -DCMAKE_CXX_COMPILER=clang++ (cmake "
                      "--preset fuzz); on Debian, libFuzzer comes with libclang-rt-14-dev")
endif()

set(LPVBOX_FUZZ_SANITIZERS address,undefined)
set(LPVBOX_FUZZ_COMPILE_FLAGS -fno-omit-frame-pointer -fno-sanitize-recover=all -g)

include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer,${LPVBOX_FUZZ_SANITIZERS}")
set(CMAKE_REQUIRED_LINK_OPTIONS "-fsanitize=fuzzer,${LPVBOX_FUZZ_SANITIZERS}")
check_cxx_source_compiles(
  "#include <cstddef>
   #include <cstdint>
   extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }"
  LPVBOX_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
unset(CMAKE_REQUIRED_LINK_OPTIONS)
if(NOT LPVBOX_HAVE_LIBFUZZER)
  message(FATAL_ERROR "${CMAKE_CXX_COMPILER} cannot link with -fsanitize=fuzzer: install the "
                      "compiler runtime (Debian: libclang-rt-14-dev)")
endif()

if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  foreach(library lpvbox lpvbox_highway)
    target_compile_options(${library} PRIVATE -fsanitize=fuzzer-no-link,${LPVBOX_FUZZ_SANITIZERS}
                                              ${LPVBOX_FUZZ_COMPILE_FLAGS})
  endforeach()
endif()

# One target per reader: fuzz_model_reader (spec/model-format.md), fuzz_scenario_reader
# (spec/highway.md scenario files); and fuzz_predict, end to end: a model through predict and
# certify (issue 24).
set(lpvbox_fuzz_model_reader_library lpvbox::lpvbox)
set(lpvbox_fuzz_scenario_reader_library lpvbox::highway)
set(lpvbox_fuzz_predict_library lpvbox::lpvbox)
foreach(reader model_reader scenario_reader predict)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE ${lpvbox_fuzz_${reader}_library})
  target_compile_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer,${LPVBOX_FUZZ_SANITIZERS}
                                                ${LPVBOX_FUZZ_COMPILE_FLAGS})
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer,${LPVBOX_FUZZ_SANITIZERS})
  lpvbox_set_warnings(fuzz_${reader})

  # With tests enabled, every seed input is run once (a regression check, not fuzzing).
  if(LPVBOX_BUILD_TESTS)
    add_test(NAME fuzz_${reader}_corpus
             COMMAND fuzz_${reader} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${reader})
  endif()
endforeach()
