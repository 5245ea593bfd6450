# The live server (maglev-live): a run or a recording served to Foxglove / Lichtblick over the
# Foxglove WebSocket protocol, and the built-in page, on one port (Boost.Beast, header-only
# from Debian's libboost-dev).
find_package(Boost 1.74 REQUIRED)

maglev_library(maglev_live ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS maglev_runtime maglev_recording maglev_idl maglev_launcher Boost::boost
       nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)
# Beast's own headers trip our warning set; they are system headers to us.
target_include_directories(maglev_live SYSTEM PUBLIC ${Boost_INCLUDE_DIRS})

maglev_executable(maglev-live ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp maglev_live maglev_participant)

# The page, next to the binaries (build/share/maglev/web, and <prefix>/share/maglev/web when
# installed), with uPlot from the npm packages scripts/setup installs (tools/node).
set(MAGLEV_WEB_DIR ${CMAKE_BINARY_DIR}/share/maglev/web)
file(GLOB MAGLEV_WEB_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/*)
set(MAGLEV_UPLOT_DIR ${CMAKE_SOURCE_DIR}/tools/node/node_modules/uplot)
set(MAGLEV_UPLOT_FILES ${MAGLEV_UPLOT_DIR}/dist/uPlot.iife.min.js ${MAGLEV_UPLOT_DIR}/dist/uPlot.min.css
  ${MAGLEV_UPLOT_DIR}/LICENSE)
if(NOT EXISTS ${MAGLEV_UPLOT_DIR}/dist/uPlot.iife.min.js)
  message(WARNING "uPlot is missing (${MAGLEV_UPLOT_DIR}): run scripts/setup, or the live page "
                  "has no plots")
  set(MAGLEV_UPLOT_FILES)
endif()
set(MAGLEV_WEB_OUTPUTS)
foreach(file ${MAGLEV_WEB_FILES})
  get_filename_component(name ${file} NAME)
  list(APPEND MAGLEV_WEB_OUTPUTS ${MAGLEV_WEB_DIR}/${name})
  add_custom_command(OUTPUT ${MAGLEV_WEB_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${file} ${MAGLEV_WEB_DIR}/${name} DEPENDS ${file} VERBATIM)
endforeach()
foreach(file ${MAGLEV_UPLOT_FILES})
  get_filename_component(name ${file} NAME)
  if(name STREQUAL "LICENSE")
    set(name "uPlot.LICENSE.txt")
  endif()
  list(APPEND MAGLEV_WEB_OUTPUTS ${MAGLEV_WEB_DIR}/vendor/${name})
  add_custom_command(OUTPUT ${MAGLEV_WEB_DIR}/vendor/${name}
    COMMAND ${CMAKE_COMMAND} -E copy ${file} ${MAGLEV_WEB_DIR}/vendor/${name} DEPENDS ${file}
    VERBATIM)
endforeach()
add_custom_target(maglev_live_web ALL DEPENDS ${MAGLEV_WEB_OUTPUTS})
add_dependencies(maglev-live maglev_live_web)
# Where the page is when the binary is not next to a share/maglev/web (moved elsewhere).
target_compile_definitions(maglev-live PRIVATE MAGLEV_SOURCE_WEB_DIR="${MAGLEV_WEB_DIR}")
install(TARGETS maglev-live RUNTIME DESTINATION bin)
install(DIRECTORY ${MAGLEV_WEB_DIR} DESTINATION share/maglev)

maglev_unit_test(unit_live live LIBS maglev_live)
