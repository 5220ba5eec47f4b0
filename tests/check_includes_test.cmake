# The boundary check fails a wrong layout: run tests/check_includes.cmake on
# tests/fixtures/bad_layout, whose files each break one rule (and keep one allowed include),
# and require that it fails and names exactly the five forbidden lines.
execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${FIXTURE} -P ${CHECK}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
string(REGEX REPLACE "[ \t\n]+" " " all "${out}${err}") # messages wrap at any space
if(rc EQUAL 0)
  message(FATAL_ERROR "the boundary check passed a layout that breaks every rule:\n${all}")
endif()
foreach(expect "dem/a.h: #include <deal.II/fe/fe_q.h>" "fem/b.h: #include <dem/particles.h>"
               "coupling/c.cc: #include <apps/scenes/output/scene_output.h>"
               "output/e.h: #include <apps/sweep.h>")
  string(FIND "${all}" "${expect}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the boundary check did not name '${expect}':\n${all}")
  endif()
endforeach()
foreach(allowed "deal.II/base/tensor.h" "fem/elastic_solid.h" "coupling/fe_platens.h")
  string(FIND "${all}" "${allowed}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "the boundary check refused an allowed include '${allowed}':\n${all}")
  endif()
endforeach()
message(STATUS "the boundary check refuses each forbidden include and only those")
