# Module boundaries (README.md "Layout", STYLE.md §1): the layers point down only,
#   apps/ (the program)  ->  apps/scenes/ (scenes and what they write)  ->  coupling/  ->  dem/, fem/
# Fails, naming each file and line, if
#   - a dem/ file includes a deal.II module other than base, or fem/, coupling/ or apps/;
#   - a fem/ file includes dem/, coupling/ or apps/;
#   - a coupling/ file includes apps/ (a scene, the scene output or the program);
#   - an apps/scenes/ file includes the program's own files (apps/*.h outside apps/scenes/).
# Every folder is searched recursively, so a new subfolder is checked as soon as it exists.
cmake_policy(SET CMP0007 NEW)
set(bad "")
function(forbid folder regex)
  file(GLOB_RECURSE files ${SOURCE_DIR}/${folder}/*.h ${SOURCE_DIR}/${folder}/*.cc)
  if(NOT files)
    set(bad "${bad};${folder}/: no sources found (moved? update tests/check_includes.cmake)" PARENT_SCOPE)
    return()
  endif()
  set(found "")
  foreach(f ${files})
    file(STRINGS ${f} lines REGEX "#include[ \t]*[<\"](${regex})")
    foreach(l ${lines})
      # dem/ may use deal.II's base module
      if(folder STREQUAL "dem" AND l MATCHES "deal\\.II/base/")
        continue()
      endif()
      list(APPEND found "${f}: ${l}")
    endforeach()
  endforeach()
  set(bad "${bad};${found}" PARENT_SCOPE)
endfunction()

forbid(dem "deal\\.II/|fem/|coupling/|apps/")
forbid(fem "dem/|coupling/|apps/")
forbid(coupling "apps/")
# the scenes library may not reach up into the program (apps/carneiro.cc, scene_dispatch, sweep)
forbid(apps/scenes "apps/[a-z_]+\\.h")

list(FILTER bad EXCLUDE REGEX "^$")
if(bad)
  string(REPLACE ";" "\n" msg "${bad}")
  message(FATAL_ERROR "forbidden includes:\n${msg}")
endif()
message(STATUS "module boundaries respected")
