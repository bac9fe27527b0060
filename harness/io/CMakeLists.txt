# Files as geoloc writes them: staged files and directories published by one
# rename (atomic_file.h), CSV tables (csv_table.h), the journals' checksum
# (journal_checksum.h), and the self-contained HTML page (html_report.h) with
# Vega, Vega-Lite and vega-embed inlined.
geoloc_harness_module(io
  SOURCES src/atomic_file.cpp src/csv_table.cpp src/html_report.cpp src/journal_checksum.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/generated/vega_scripts.cpp
  PUBLIC geoloc_scenes geoloc_util
  PRIVATE ZLIB::ZLIB nlohmann_json::nlohmann_json)

# The report's JavaScript (html_report.h), embedded from web/node_modules
# (web/package.json, installed by scripts/install-deps.sh with npm ci).
set(GEOLOC_NODE_MODULES ${PROJECT_SOURCE_DIR}/web/node_modules)
set(vega_packages vega vega-lite vega-embed)
set(vega_inputs "")
foreach(package IN LISTS vega_packages)
  foreach(file build/${package}.min.js package.json)
    if(NOT EXISTS ${GEOLOC_NODE_MODULES}/${package}/${file})
      message(FATAL_ERROR "${GEOLOC_NODE_MODULES}/${package}/${file} is missing: the HTML "
                          "reports inline it. Run scripts/install-deps.sh (or: npm ci --prefix "
                          "${PROJECT_SOURCE_DIR}/web), then configure again.")
    endif()
    list(APPEND vega_inputs ${GEOLOC_NODE_MODULES}/${package}/${file})
  endforeach()
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/vega_scripts.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/vega_scripts.cpp
          "-DPACKAGES=${vega_packages}" -DNODE_MODULES=${GEOLOC_NODE_MODULES}
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedScripts.cmake
  DEPENDS ${vega_inputs} ${PROJECT_SOURCE_DIR}/cmake/EmbedScripts.cmake
  COMMENT "Embedding Vega, Vega-Lite and vega-embed for report.html"
  VERBATIM)
# Half a megabyte in one literal: more than the C standard's minimum, which
# -Wpedantic warns about; GCC and Clang take it.
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/generated/vega_scripts.cpp PROPERTIES
  COMPILE_OPTIONS -Wno-overlength-strings
  INCLUDE_DIRECTORIES ${CMAKE_CURRENT_SOURCE_DIR}/src)
