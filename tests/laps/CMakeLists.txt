# The lap models of examples/laps/, examples/car/ and examples/motorcycle/ end to end (label laps): costate_ring exported by
# `costate track export`, solved from the models' own starts (the guess: centre line, a quasi-steady or constant speed) through the models' continuation, then
#   laps_qss_open / laps_qss_cyclic   an independent quasi-steady lap along the optimal line (3000 intervals)
#   laps_ordering                     more grip / power never slower, more mass / drag never faster (500)
#   laps_sensitivity                  summary.json's dJ/dc for m, P, mu against central differences (500)
#   laps_direct_cyclic                costate verify --direct (Ipopt, same mesh) of the periodic lap (500)
# Python (numpy, scipy: scripts/install-deps) drives the CLI; /usr/bin/python3 is preferred because
# a python3 earlier on PATH may lack numpy.
find_program(COSTATE_LAPS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT COSTATE_LAPS_PYTHON)
  find_program(COSTATE_LAPS_PYTHON NAMES python3)
endif()
set(laps_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(laps_driver ${CMAKE_CURRENT_SOURCE_DIR}/lap_tests.py)
set(laps_cli --costate $<TARGET_FILE:costate>)

add_test(NAME laps_export COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} export ${laps_work} ${laps_cli})
set_tests_properties(laps_export PROPERTIES FIXTURES_SETUP laps_ring LABELS laps)

# The budgets: 102 and 105 Newton iterations measured (examples/laps/README.md), 10 % spare.
add_test(NAME laps_qss_open COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} qss ${laps_work} point_mass_ring --mesh 3000 --budget 115 ${laps_cli})
add_test(NAME laps_qss_cyclic COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} qss ${laps_work} point_mass_ring_cyclic --mesh 3000 --budget 115 ${laps_cli})
# The point mass on the nine circuits of ../shared/tracks/tumftm (skipped without ../shared), open
# and periodic at 1000 intervals, each in at most 110 iterations (79 to 100 measured).
add_test(NAME laps_circuits COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} circuits ${laps_work} point_mass_ring
  --tracks ${PROJECT_SOURCE_DIR}/../shared/tracks/tumftm --mesh 1000 --budget 110 ${laps_cli})
# The motorcycle on the same nine circuits at 1000 intervals: the open lap from its own start, the
# periodic lap from it (restarted at its final speed, then the cyclic file), each within its budget
# (measured with freshly generated plugins, as CI builds them: open laps 214 to 381 iterations, Sakhir
# the most; periodic 70 to 514 with the restart, which takes 41 to 395; see examples/motorcycle/README.md).
# The tables are
# interpolated by splines, as costate track export advises for a fitted centre line: with linear
# interpolation the open lap of Sakhir stalls at s = 0.93 of the sharpening phase.
add_test(NAME laps_circuits_motorcycle COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} circuits ${laps_work} motorcycle/ring
  --tracks ${PROJECT_SOURCE_DIR}/../shared/tracks/tumftm --mesh 1000 --interpolation spline --periodic-from-open --budget 420 --periodic-budget 600 ${laps_cli})
# The single-track car on the same circuits, as the motorcycle (measured: open laps 193 to 295
# iterations, periodic 136 to 523 with the restart, which takes 102 to 354; Brands Hatch 431 or 523,
# as its one Newton solve from the restart succeeds or fails, with two plugins of one model file,
# docs/architecture.md).
add_test(NAME laps_circuits_car COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} circuits ${laps_work} car/ring
  --tracks ${PROJECT_SOURCE_DIR}/../shared/tracks/tumftm --mesh 1000 --interpolation spline --periodic-from-open --budget 330 --periodic-budget 600 ${laps_cli})
set_tests_properties(laps_circuits laps_circuits_motorcycle laps_circuits_car PROPERTIES LABELS "laps;slow" SKIP_RETURN_CODE 77 TIMEOUT 1800)
add_test(NAME laps_ordering COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} ordering ${laps_work} point_mass_ring --mesh 500 ${laps_cli})
add_test(NAME laps_sensitivity COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} sensitivity ${laps_work} point_mass_ring --mesh 500 ${laps_cli})
add_test(NAME laps_direct_cyclic COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} direct ${laps_work} point_mass_ring_cyclic --mesh 500 ${laps_cli})
set_tests_properties(laps_sensitivity laps_direct_cyclic PROPERTIES FIXTURES_REQUIRED laps_ring LABELS laps TIMEOUT 900)
# Label slow: left out of the default scripts/test (scripts/test --all and CI run them).
set_tests_properties(laps_qss_open laps_qss_cyclic laps_ordering PROPERTIES
  FIXTURES_REQUIRED laps_ring LABELS "laps;slow" TIMEOUT 900)
add_test(NAME laps_models_agree COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} agree ${laps_work})
set_tests_properties(laps_models_agree PROPERTIES LABELS laps)

# The motorcycle on the seed paper's U-curve, both cases from one plugin (examples/motorcycle/):
# converged to 1e-10, case 2 not slower, starting at the right edge and leaning, case 1
# counter-steering before the curve and case 2 less than half as much,
# the mid-arc lean at its steady value, dT/dc for mass, grip and power against central differences
# (1e-3) and their orderings, the frozen-control shooting defect of case 1 falling like h^2 (500,
# 1000, 2000 intervals); plots and u_curve.json in work/u_curve.
add_test(NAME motorcycle_u_curve COMMAND ${COSTATE_LAPS_PYTHON} ${PROJECT_SOURCE_DIR}/examples/motorcycle/u_curve_cases.py
  ${laps_work}/u_curve --check ${laps_cli})
set_tests_properties(motorcycle_u_curve PROPERTIES LABELS "laps;slow" TIMEOUT 600)

# The single-track car and the motorcycle on the embedded circuit (examples/car/, examples/motorcycle/):
# the open lap from the model's own start through the model's continuation, then the periodic lap from it,
# both to the scaled residual 1e-10 and passing costate verify --direct; the car also faster with more grip and more power (each from the
# model's own start) and not faster than the point mass of the same car data (its periodic lap).
# Budgets of the open laps: 214 (car) and 192 (motorcycle) Newton iterations measured, 10 % spare.
add_test(NAME laps_car COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} vehicle ${laps_work} car/ring --mesh 1500
  --faster mu=1.05 P=253000 --point-mass --budget 235 ${laps_cli})
add_test(NAME laps_motorcycle COMMAND ${COSTATE_LAPS_PYTHON} ${laps_driver} vehicle ${laps_work} motorcycle/ring --mesh 1500
  --budget 210 ${laps_cli})
set_tests_properties(laps_car laps_motorcycle PROPERTIES FIXTURES_REQUIRED laps_ring LABELS "laps;slow" TIMEOUT 1800)
