# Checks a SIMD path's joined object (CMakeLists.txt): its entry points are global, and it has
# no static initializers, which every processor would run at start-up, in the path's
# instructions, before the path is chosen.
execute_process(COMMAND ${READELF} -S -W ${OBJECT} OUTPUT_VARIABLE sections RESULT_VARIABLE failed)
if(failed)
  message(FATAL_ERROR "${READELF} cannot read ${OBJECT}")
endif()
if(sections MATCHES "\\.init_array|\\.ctors")
  message(FATAL_ERROR "${OBJECT}: the ${PATH} SIMD path has static initializers (.init_array): a file of "
                      "SENCA_SIMD_SOURCES defines a namespace-scope object that needs code to construct; make it "
                      "constexpr or a function-local static")
endif()
execute_process(COMMAND ${READELF} -s -W ${OBJECT} OUTPUT_VARIABLE symbols)
string(LENGTH ${PATH} length)
if(NOT symbols MATCHES "GLOBAL +DEFAULT +[0-9]+ _ZN5senca4simd${length}${PATH}10draw_frame")
  message(FATAL_ERROR "${OBJECT}: no global senca::simd::${PATH}::draw_frame")
endif()
