# Example scenes, run by ctest at a small size: the run must succeed and
# summary.json must show the outcome that fits the scene (tests/run_example.cmake:
# the specimen fails for brazilian and the calibration tests, the Hondros errors
# are within their bounds, the packing is dense).
function(carneiro_example name prm)
  carneiro_example_of_kind(${name} ${prm} brazilian ${ARGN})
endfunction()
function(carneiro_example_of_kind name prm kind)
  # reference results (tests/reference/README.md; tests/update_references.sh regenerates them)
  set(_reference "")
  if(EXISTS ${PROJECT_SOURCE_DIR}/tests/reference/${name}.json)
    set(_reference ${PROJECT_SOURCE_DIR}/tests/reference/${name}.json)
  endif()
  add_test(NAME example_${name}
    COMMAND ${CMAKE_COMMAND}
      -DCARNEIRO=$<TARGET_FILE:carneiro>
      -DPRM=${CMAKE_CURRENT_SOURCE_DIR}/${prm}
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/examples/${name}
      -DKIND=${kind}
      "-DARGS=${ARGN}"
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DREFERENCE=${_reference}
      -P ${PROJECT_SOURCE_DIR}/tests/run_example.cmake)
  set_tests_properties(example_${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 900)
endfunction()

carneiro_example(brazilian_2d brazilian_2d.prm "Disk/Diameter=0.025;Output/VTU interval=0")
carneiro_example(brazilian_isrm_2d brazilian_isrm_2d.prm "Disk/Diameter=0.025;Output/VTU interval=0")
carneiro_example(brazilian_3d brazilian_3d.prm
  "Disk/Diameter=0.012;Disk/Thickness=0.005;Packing/Porosity=0.42;Platens/Speed=0.025;Output/VTU interval=0")
carneiro_example_of_kind(uniaxial_2d uniaxial_2d.prm calibration "Specimen/Width=0.0125;Specimen/Height=0.025")
carneiro_example_of_kind(direct_tension_2d direct_tension_2d.prm calibration
  "Specimen/Width=0.0125;Specimen/Height=0.025")
carneiro_example_of_kind(hondros_fe_2d hondros_fe_2d.prm hondros_fe "")
carneiro_example_of_kind(hondros_dem_2d hondros_dem_2d.prm hondros_dem "")
# DEM core in an FE far field (coupling/hybrid_setup.h), full size: about 12 s.
carneiro_example_of_kind(hondros_hybrid_2d hondros_hybrid_2d.prm hondros_hybrid "")
carneiro_example_of_kind(packing_2d packing_2d.prm packing "Disk/Diameter=0.025")
# Hybrid disk (DEM band + crushed zones, FE far field): D = 40 mm with the band and zones
# scaled to keep the process zone out of the overlap, platens twice as fast: about 45 s.
carneiro_example(brazilian_hybrid_2d brazilian_hybrid_2d.prm
  "Disk/Diameter=0.04;DEM region/Band width=0.028;DEM region/Zone radius=0.012;Platens/Speed=0.025;Output/VTU interval=0")
# 3D hybrid cylinder (DEM slab + crushed-zone cylinders, 3D FE far field, far-field constants
# measured on a calibration cylinder): D = 12 mm, t = 4 mm, platens four times as fast: about 12 s.
# The first drop stops (Stop drop displacement = 0): this 210-sphere cylinder fails at a contact,
# and reloaded it spins and reaches the platen-strain limit unfailed.
carneiro_example(brazilian_hybrid_3d brazilian_hybrid_3d.prm
  "Disk/Diameter=0.012;Disk/Thickness=0.004;Packing/Porosity=0.42;DEM region/Band width=0.003;DEM region/Zone radius=0.0025;Platens/Speed=0.05;Output/VTU interval=0;Loading/Stop drop displacement=0")
# Hybrid disk with a growing DEM region (automatic region at Threshold 1.5, DEM region/Growth):
# the whole example, about 20 s.
carneiro_example(brazilian_growing_2d brazilian_growing_2d.prm "Output/VTU interval=0")
# Elastic FE flat platens (steel), back faces driven, platens twice as fast: about 25 s.
carneiro_example(brazilian_fe_platens_2d brazilian_fe_platens_2d.prm "Platens/Speed=0.0125;Output/VTU interval=0")

# Example sweeps (beyond tests/sweep_test.sh, which exercises sweep_beta.prm in depth)
function(carneiro_sweep_example name prm)
  add_test(NAME sweep_${name}
    COMMAND ${CMAKE_COMMAND}
      -DCARNEIRO=$<TARGET_FILE:carneiro>
      -DPRM=${CMAKE_CURRENT_SOURCE_DIR}/${prm}
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/examples/sweep_${name}
      -P ${PROJECT_SOURCE_DIR}/tests/run_sweep_example.cmake)
  set_tests_properties(sweep_${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 600 PROCESSORS 2)
endfunction()

carneiro_sweep_example(platens sweep_platens.prm)

# The plots show the run's numbers (tests/plot_test.py): drawn on the outputs of two example runs.
find_program(CARNEIRO_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(CARNEIRO_SYSTEM_PYTHON)
  add_test(NAME plot_scripts
    COMMAND ${CARNEIRO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/plot_test.py ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/examples/brazilian_2d ${CMAKE_CURRENT_BINARY_DIR}/examples/uniaxial_2d)
  set_tests_properties(example_brazilian_2d example_uniaxial_2d PROPERTIES FIXTURES_SETUP plot_inputs)
  set_tests_properties(plot_scripts PROPERTIES FIXTURES_REQUIRED plot_inputs TIMEOUT 120 RESOURCE_LOCK example_plots)
  # The crack pictures (tests/plot_pictures_test.py): 2D, hybrid and 3D example outputs and synthetic ones.
  add_test(NAME plot_pictures
    COMMAND ${CARNEIRO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/plot_pictures_test.py ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/examples/brazilian_2d ${CMAKE_CURRENT_BINARY_DIR}/examples/brazilian_hybrid_2d
            ${CMAKE_CURRENT_BINARY_DIR}/examples/brazilian_3d)
  set_tests_properties(example_brazilian_hybrid_2d example_brazilian_3d PROPERTIES FIXTURES_SETUP picture_inputs)
  set_tests_properties(plot_pictures PROPERTIES FIXTURES_REQUIRED "plot_inputs;picture_inputs" TIMEOUT 120
                                                RESOURCE_LOCK example_plots)
  # The sweep plot on synthetic sweep.csv files (tests/plot_sweep_test.py): seeds as error bars, scenario markers.
  add_test(NAME plot_sweep_script
    COMMAND ${CARNEIRO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/plot_sweep_test.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(plot_sweep_script PROPERTIES TIMEOUT 60)
  # results.h5 holds statistics.csv and events.csv with units; the frames at the first break and
  # the peak; the frame arrays decode (tests/output_record_test.py)
  add_test(NAME output_record
    COMMAND ${CARNEIRO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/output_record_test.py
            ${CMAKE_CURRENT_BINARY_DIR}/examples/brazilian_2d 100)
  set_tests_properties(output_record PROPERTIES FIXTURES_REQUIRED plot_inputs TIMEOUT 120)
  # the ETA's forecast of the run's steps against the steps it took, on every Brazilian example
  set(_eta_examples brazilian_2d brazilian_isrm_2d brazilian_3d brazilian_hybrid_2d brazilian_hybrid_3d
                    brazilian_fe_platens_2d)
  set(_eta_dirs "")
  foreach(_e ${_eta_examples})
    set_property(TEST example_${_e} APPEND PROPERTY FIXTURES_SETUP eta_inputs)
    list(APPEND _eta_dirs ${CMAKE_CURRENT_BINARY_DIR}/examples/${_e})
  endforeach()
  add_test(NAME eta_forecast COMMAND ${CARNEIRO_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/tests/eta_forecast_test.py
                                     ${_eta_dirs})
  set_tests_properties(eta_forecast PROPERTIES FIXTURES_REQUIRED eta_inputs TIMEOUT 60)
endif()
