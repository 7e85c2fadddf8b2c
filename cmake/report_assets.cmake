# The plotting library of the report pages (Vega, Vega-Lite, vega-embed), embedded into the
# grancal library at build time from node_modules/ (installed by scripts/assets.sh with
# `npm ci` from package-lock.json), so that the binary writes self-contained pages.
#
# If node_modules/ lacks the scripts, configuring warns and builds the documented fallback:
# pages with every table, figure and image but no plots, each plot replaced by a note
# (docs/REPORTS.md); the browser test then fails and says how to install the assets.
set(GRANCAL_NODE_MODULES "${PROJECT_SOURCE_DIR}/node_modules" CACHE PATH "node_modules folder with the report assets (scripts/assets.sh)")

function(grancal_report_assets target)
  set(names vega vega-lite vega-embed)
  set(files "${GRANCAL_NODE_MODULES}/vega/build/vega.min.js" "${GRANCAL_NODE_MODULES}/vega-lite/build/vega-lite.min.js"
            "${GRANCAL_NODE_MODULES}/vega-embed/build/vega-embed.min.js")
  set(found ON)
  foreach(f IN LISTS files)
    if(NOT EXISTS "${f}")
      set(found OFF)
    endif()
    if(f MATCHES "[\"\\\\]")
      message(FATAL_ERROR "report assets: the path '${f}' holds a quote or backslash; move the source tree")
    endif()
  endforeach()
  set(gen "${CMAKE_CURRENT_BINARY_DIR}/generated/report_assets.cpp")
  if(found)
    set(versions "")
    foreach(n IN LISTS names)
      set(pkg "${GRANCAL_NODE_MODULES}/${n}/package.json")
      file(READ "${pkg}" text)
      string(JSON v GET "${text}" version)
      list(APPEND versions "${n} ${v}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${pkg}")
    endforeach()
    list(JOIN versions ", " versions)
    list(GET files 0 GRANCAL_VEGA_JS)
    list(GET files 1 GRANCAL_VEGA_LITE_JS)
    list(GET files 2 GRANCAL_VEGA_EMBED_JS)
    set(GRANCAL_REPORT_PLOTS 1)
    message(STATUS "report assets: ${versions} (from ${GRANCAL_NODE_MODULES})")
  else()
    set(versions "")
    set(GRANCAL_REPORT_PLOTS 0)
    message(WARNING "report assets missing (${GRANCAL_NODE_MODULES}/vega/build/vega.min.js): run `bash scripts/assets.sh` "
                    "(npm ci) and configure again. Building the fallback: report pages without plots.")
  endif()
  set(GRANCAL_REPORT_LIBRARY_VERSIONS "${versions}")
  configure_file("${PROJECT_SOURCE_DIR}/cmake/report_assets.cpp.in" "${gen}" @ONLY)
  target_sources(${target} PRIVATE "${gen}")
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  if(found)
    set_source_files_properties("${gen}" PROPERTIES OBJECT_DEPENDS "${files}")
  endif()
endfunction()
