# Runs one example scene with overrides (ARGS: list of Section/Entry=value) and
# checks the outcome written to summary.json; KIND selects the files and checks
# that fit the scene (brazilian, calibration, hondros_fe, hondros_dem, hondros_hybrid, packing).
# summary.json is parsed as JSON (string(JSON)): a key that is missing, null (how
# a non-finite number is written), or not a number fails the check.  With REFERENCE
# (tests/reference/NAME.json) the run is also compared with its reference results
# (tests/compare_reference.py: per-quantity tolerances justified in tests/reference/tolerances.py).
if(NOT KIND)
  set(KIND brazilian)
endif()
set(cmd ${CARNEIRO} ${PRM} --output ${OUT} --threads 1)
foreach(a ${ARGS})
  list(APPEND cmd --set "${a}")
endforeach()
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${cmd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "carneiro exited with ${rc}:\n${err}")
endif()

set(files summary.json parameters.prm)
if(KIND STREQUAL "brazilian")
  list(APPEND files results.h5 statistics.csv events.csv particles.pvd cracks.pvd plots/load_displacement.png
       plots/crack_map.png)
elseif(KIND STREQUAL "calibration")
  list(APPEND files results.h5 statistics.csv events.csv particles.pvd cracks.pvd plots/stress_strain.png
       plots/crack_map.png)
elseif(KIND STREQUAL "hondros_fe")
  list(APPEND files profiles.csv plots/stress_profiles.png)
elseif(KIND STREQUAL "hondros_dem" OR KIND STREQUAL "hondros_hybrid")
  list(APPEND files profiles.csv statistics.csv results.h5 plots/stress_profiles.png)
elseif(KIND STREQUAL "packing")
  list(APPEND files packing.h5)
endif()
foreach(f ${files})
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "missing output ${OUT}/${f}")
  endif()
endforeach()
file(READ ${OUT}/summary.json summary)
string(JSON _n ERROR_VARIABLE _err LENGTH "${summary}")
if(_err)
  message(FATAL_ERROR "summary.json is not valid JSON (${_err}):\n${summary}")
endif()

# the value of KEY in summary.json, which must be of JSON type TYPE (NUMBER, BOOLEAN, STRING)
function(summary_value out key type)
  string(JSON _type ERROR_VARIABLE _err TYPE "${summary}" ${key})
  if(_err)
    message(FATAL_ERROR "summary.json has no key ${key}:\n${summary}")
  endif()
  if(NOT _type STREQUAL type)
    message(FATAL_ERROR "summary.json: ${key} is ${_type}, expected ${type} (null is how a NaN or inf is written):\n${summary}")
  endif()
  string(JSON _v GET "${summary}" ${key})
  set(${out} "${_v}" PARENT_SCOPE)
endfunction()

# a number from summary.json must lie in [low, high]
function(expect_in_range key low high)
  summary_value(v ${key} NUMBER)
  if(v LESS ${low} OR v GREATER ${high})
    message(FATAL_ERROR "${key} = '${v}' is outside [${low}, ${high}]:\n${summary}")
  endif()
endfunction()

# a boolean from summary.json must be true
function(expect_true key)
  summary_value(v ${key} BOOLEAN)
  if(NOT v)
    message(FATAL_ERROR "${key} is ${v}, expected true:\n${summary}")
  endif()
endfunction()

if(KIND STREQUAL "brazilian" OR KIND STREQUAL "calibration")
  expect_true(failed)
  expect_in_range(peak_load_N 1e-30 1e30)
  expect_in_range(energy_balance_error 0 0.02)
endif()
if(KIND STREQUAL "brazilian")
  expect_in_range(global_peak_load_N 1e-30 1e30)
endif()
if(KIND STREQUAL "calibration")
  expect_in_range(youngs_modulus_Pa 1e6 1e13)
  expect_in_range(poisson_ratio 0 0.5)
elseif(KIND STREQUAL "hondros_fe")
  # PHYSICS.md 5.5: < 1 % of sigma0 at rho <= 0.5
  expect_in_range(max_error_loaded_diameter 0 0.01)
  expect_in_range(max_error_horizontal_diameter 0 0.01)
elseif(KIND STREQUAL "hondros_dem")
  # the measured seed-to-seed scatter, mean + 2 std over packing seeds 1-6 (tests/unit/coupling/scenes_test.cc,
  # DemDiskAgainstHondros: the same disk and packing; this example gives the same numbers, seeds 1-3:
  # 0.428 0.078 0.271 loaded, 0.321 0.091 0.245 horizontal); was 0.55 = 10 % of 4.1 sigma0 plus the run's own noise
  expect_in_range(max_error_loaded_diameter 0 0.46)
  expect_in_range(max_error_horizontal_diameter 0 0.39)
  expect_true(equilibrium_reached)
elseif(KIND STREQUAL "hondros_hybrid")
  # the same band as the DEM disk (the core circles are DEM circles, no worse than the all-particle disk's
  # within the seed scatter of the difference, 0.018: hybrid_verification_test.cc; the FE points beyond the
  # overlap feel the core's stiffer compression: measured 0.30 loaded, 0.28 horizontal on the example); the
  # relaxation conserves energy
  expect_in_range(max_error_loaded_diameter 0 0.46)
  expect_in_range(max_error_horizontal_diameter 0 0.39)
  expect_in_range(energy_balance_error 0 1e-3)
  expect_in_range(profile_points_dem_core 2 1000)
  expect_in_range(profile_points_fe_far_field 2 1000)
  expect_true(equilibrium_reached)
elseif(KIND STREQUAL "packing")
  expect_in_range(n_particles 100 1e9)
  expect_in_range(porosity 0.1 0.25)
  expect_in_range(floater_fraction 0 0.05)
endif()

if(REFERENCE)
  find_program(PYTHON3 python3 REQUIRED)
  execute_process(COMMAND ${PYTHON3} ${SOURCE_DIR}/tests/compare_reference.py ${OUT} ${REFERENCE}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the results differ from the reference ${REFERENCE}:\n${out}${err}")
  endif()
endif()
