# lpvbox_embed_text(TARGET INPUT NAMESPACE SYMBOL): compiles the text file INPUT (relative to the
# current source directory) into TARGET as `extern const char SYMBOL[]` in NAMESPACE, through a
# C++ raw string literal generated at build time, so that a resource (the viewer page of
# `lpvbox highway`, src/highway/output/viewer_template.html) stays a readable file of its own and the
# library needs no file at run time. Editing INPUT regenerates the source.
#
# The same file run as a script (cmake -P) does the generation: -DINPUT, -DOUTPUT, -DNAMESPACE,
# -DSYMBOL.
if(CMAKE_SCRIPT_MODE_FILE)
  file(READ "${INPUT}" content)
  set(delimiter "lpvbox_embed")
  string(FIND "${content}" ")${delimiter}\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${INPUT} contains )${delimiter}\", the raw string's delimiter")
  endif()
  get_filename_component(name "${INPUT}" NAME)
  file(WRITE "${OUTPUT}.tmp"
       "// Generated from ${name} by cmake/LpvboxEmbedText.cmake: edit ${name}, not this file.\n"
       "namespace ${NAMESPACE} {\n"
       "extern const char ${SYMBOL}[];\n"
       "const char ${SYMBOL}[] = R\"${delimiter}(${content})${delimiter}\";\n"
       "}  // namespace ${NAMESPACE}\n")
  # Only touch the output when it changes, so that an unchanged input rebuilds nothing.
  execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUTPUT}.tmp" "${OUTPUT}")
  file(REMOVE "${OUTPUT}.tmp")
  return()
endif()

set(LPVBOX_EMBED_TEXT_SCRIPT "${CMAKE_CURRENT_LIST_FILE}")

function(lpvbox_embed_text target input namespace symbol)
  get_filename_component(input_path "${input}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  get_filename_component(input_name "${input}" NAME_WE)
  set(output "${CMAKE_CURRENT_BINARY_DIR}/embedded/${input_name}.cpp")
  add_custom_command(
    OUTPUT "${output}"
    COMMAND ${CMAKE_COMMAND} -DINPUT=${input_path} -DOUTPUT=${output} -DNAMESPACE=${namespace}
            -DSYMBOL=${symbol} -P ${LPVBOX_EMBED_TEXT_SCRIPT}
    DEPENDS "${input_path}" "${LPVBOX_EMBED_TEXT_SCRIPT}"
    COMMENT "Embedding ${input}"
    VERBATIM)
  target_sources(${target} PRIVATE "${output}")
endfunction()
