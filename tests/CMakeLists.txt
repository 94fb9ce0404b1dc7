include(GoogleTest)

# One GoogleTest executable per module: tests/<module>/*_test.cpp.
function(heli_tests module)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/${module}/*_test.cpp")
  if(NOT sources)
    return()
  endif()
  add_executable(heli_${module}_tests ${sources})
  target_link_libraries(heli_${module}_tests PRIVATE heli_${module} GTest::gtest_main GTest::gmock)
  heli_sees(heli_${module}_tests ${ARGN})
  heli_warnings(heli_${module}_tests)
  target_compile_definitions(heli_${module}_tests PRIVATE
                             HELI_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                             HELI_CLI="$<TARGET_FILE:heli-hil>")
  gtest_discover_tests(heli_${module}_tests DISCOVERY_TIMEOUT 120
                       WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}" PROPERTIES LABELS unit
                       ENVIRONMENT "${heli_${module}_test_environment}")
endfunction()

# Built with the sanitizers (preset `sanitize`), the tests that draw (or run heli-hil, which
# does) leave LeakSanitizer blind: Mesa's llvmpipe driver is unloaded at eglTerminate, and the
# few hundred bytes it keeps are then in no module, not to be told from ours or suppressed by
# name. There, and only there, leaks are not looked for; ASan's memory errors and UBSan stay on.
foreach(module scenes hil report campaign analysis app)
  set(heli_${module}_test_environment "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1")
endforeach()

heli_tests(core core)
# The camera model is checked against OpenCV's projection (cv::projectPoints).
target_link_libraries(heli_core_tests PRIVATE opencv_calib3d)
heli_tests(world core world)
# A wave buoy's record is read through its spectrum (cv::dft).
target_link_libraries(heli_world_tests PRIVATE opencv_core)
heli_tests(sim core world sim)
heli_tests(scenes core world scenes)
heli_tests(vision core vision)
heli_tests(control core control)
heli_tests(link core link)
heli_tests(onboard core vision control link onboard)
heli_tests(hil core world sim scenes vision control link onboard hil)
heli_tests(report core world sim scenes vision control link onboard hil report)
heli_tests(analysis core world sim scenes vision control link onboard hil report analysis)
heli_tests(campaign core world sim scenes vision control link onboard hil report campaign)
heli_tests(app ${HELI_MODULE_ORDER})
if(TARGET heli_campaign_tests)
  add_dependencies(heli_campaign_tests heli-hil)  # the campaigns' runs are its processes
endif()
if(TARGET heli_report_tests)
  add_dependencies(heli_report_tests heli-hil)  # its plots are also drawn by the command line
endif()
if(TARGET heli_analysis_tests)
  add_dependencies(heli_analysis_tests heli-hil)  # the tools are tested through its command line too
endif()
if(TARGET heli_hil_tests)
  target_link_libraries(heli_hil_tests PRIVATE CLI11::CLI11)
  add_dependencies(heli_hil_tests heli-hil heli-hil-onboard)
  # The bad-input corpus is read when the tests are discovered: a new file there rebuilds the
  # test, so that it is discovered (tests/bad_input/README.md).
  file(GLOB_RECURSE bad_input_corpus CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/bad_input/*")
  set_source_files_properties("${CMAKE_SOURCE_DIR}/tests/hil/bad_input_corpus_test.cpp" PROPERTIES
                              OBJECT_DEPENDS "${bad_input_corpus}")
endif()

# The stage boundaries, proved by the compiler: what vision and control must not see fails
# to compile with their own settings; a probe of what they may see builds.
set(probe_dir "${CMAKE_SOURCE_DIR}/tests/boundary")
heli_probe(probe_vision_signals vision "${probe_dir}/sees_signals.cpp")
heli_probe(probe_vision_truth   vision "${probe_dir}/sees_truth.cpp")
heli_probe(probe_vision_sim     vision "${probe_dir}/sees_sim.cpp")
heli_probe(probe_vision_scenes  vision "${probe_dir}/sees_scenes.cpp")
heli_probe(probe_control_signals control "${probe_dir}/sees_signals.cpp")
heli_probe(probe_control_truth  control "${probe_dir}/sees_truth.cpp")
heli_probe(probe_control_sim    control "${probe_dir}/sees_sim.cpp")
heli_probe(probe_control_scenes control "${probe_dir}/sees_scenes.cpp")
foreach(stage vision control)
  set(expect_signals SUCCESS)
  set(expect_truth "not visible on board")
  set(expect_sim "sim/plant.h: No such file")
  set(expect_scenes "scenes/renderer.h: No such file")
  foreach(what signals truth sim scenes)
    add_test(NAME boundary.${stage}_${what}
             COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                     -DTARGET=probe_${stage}_${what} "-DEXPECT=${expect_${what}}"
                     -P ${CMAKE_SOURCE_DIR}/cmake/ExpectBuildFailure.cmake)
    set_tests_properties(boundary.${stage}_${what} PROPERTIES LABELS unit RESOURCE_LOCK build)
  endforeach()
endforeach()

# The configuration reference (docs/configuration.md) is what the program says of its keys.
add_test(NAME docs.configuration_reference
         COMMAND ${CMAKE_COMMAND} -DHELI_HIL=$<TARGET_FILE:heli-hil> -DREFERENCE=${CMAKE_SOURCE_DIR}/docs/configuration.md
                 -DOUT=${CMAKE_BINARY_DIR}/configuration.md -P ${CMAKE_SOURCE_DIR}/cmake/ReferenceCurrent.cmake)
set_tests_properties(docs.configuration_reference PROPERTIES LABELS unit)

add_test(NAME docs.readme_short
         COMMAND ${CMAKE_COMMAND} -DREADME=${CMAKE_SOURCE_DIR}/README.md -DMAX_LINES=250
                 -P ${CMAKE_SOURCE_DIR}/cmake/ReadmeLength.cmake)
set_tests_properties(docs.readme_short PROPERTIES LABELS unit)

# No module includes one above it in the dependency graph's order; and the scan does catch one
# (a fixture tree whose core includes sim).
add_test(NAME boundary.module_order
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} "-DORDER=${HELI_MODULE_ORDER}"
                 -P ${CMAKE_SOURCE_DIR}/cmake/ModuleOrder.cmake)
add_test(NAME boundary.module_order_catches_an_upward_include
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${probe_dir}/module_order_fixture "-DORDER=core;sim"
                 -P ${CMAKE_SOURCE_DIR}/cmake/ModuleOrder.cmake)
set_tests_properties(boundary.module_order PROPERTIES LABELS unit)
set_tests_properties(boundary.module_order_catches_an_upward_include PROPERTIES LABELS unit
                     PASS_REGULAR_EXPRESSION "core/upward.h: module core includes sim, which is above it")

add_test(NAME boundary.source_rules
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/ScanSources.cmake)
set_tests_properties(boundary.source_rules PROPERTIES LABELS unit)

# Closed-loop scenario runs: heli-hil judges the scenario's criteria against the truth and
# exits non-zero when one fails. scenarios/*.yaml are the fast tier (label `scenario`),
# scenarios/full/*.yaml the long runs (label `full`; `ctest -LE full` leaves them out).
# The aircraft's own faults, scenarios/faults/*.yaml, are fast-tier runs too (`faults.*`), and
# so are the integrity monitor's, scenarios/integrity/*.yaml (`integrity.*`), the hover
# envelope's corners, scenarios/envelope/*.yaml (`envelope.*`), and the sea's,
# scenarios/sea/*.yaml (`sea.*`).
foreach(tier IN ITEMS scenario full faults integrity envelope sea)
  set(dir "${CMAKE_SOURCE_DIR}/scenarios")
  set(label ${tier})
  if(tier STREQUAL "full")
    set(dir "${dir}/full")
  elseif(tier STREQUAL "faults" OR tier STREQUAL "integrity" OR tier STREQUAL "envelope" OR tier STREQUAL "sea")
    set(dir "${dir}/${tier}")
    set(label scenario)
  endif()
  file(GLOB scenarios CONFIGURE_DEPENDS "${dir}/*.yaml")
  foreach(scenario IN LISTS scenarios)
    get_filename_component(name "${scenario}" NAME_WE)
    add_test(NAME ${tier}.${name}
             COMMAND heli-hil run "${scenario}" --quiet --out "${CMAKE_BINARY_DIR}/scenario_runs/${tier}_${name}")
    set_tests_properties(${tier}.${name} PROPERTIES LABELS ${label} TIMEOUT 1800)
  endforeach()
endforeach()

# Fields drawn as the vision sensor asks for them against whole fields: every scenario's
# telemetry, features, events and metrics byte-identical. The short scenarios, and those whose
# events come late (the second height step, figure5's covers, the landing), in full; the others
# cut to 20 s. The link's scenarios draw whole fields either way (and run in real time).
file(GLOB identity_scenarios CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/scenarios/*.yaml"
     "${CMAKE_SOURCE_DIR}/scenarios/full/*.yaml")
set(identity_in_full altitude_change figure5 occlusion_total takeoff_landing target_track yaw_turn)
foreach(scenario IN LISTS identity_scenarios)
  get_filename_component(name "${scenario}" NAME_WE)
  set(duration -DDURATION_S=20)
  if(name IN_LIST identity_in_full)
    set(duration "")
  endif()
  add_test(NAME render_identity.${name}
           COMMAND ${CMAKE_COMMAND} -DHELI_HIL=$<TARGET_FILE:heli-hil> -DSCENARIO=${scenario}
                   -DOUT=${CMAKE_BINARY_DIR}/render_identity/${name} ${duration}
                   -P ${CMAKE_SOURCE_DIR}/cmake/RenderIdentity.cmake)
  set_tests_properties(render_identity.${name} PROPERTIES LABELS render TIMEOUT 900)
endforeach()

# The scenarios with heli-hil-onboard behind the link (scenarios/link/): real time, so each
# runs alone (RUN_SERIAL): its deadlines are the wall clock's. Where only its wall-clock
# criteria failed while the virtual machine's host stole more than 10 % of the CPU, the run
# says so and the test is skipped, not passed: that run measured the host.
file(GLOB link_scenarios CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/scenarios/link/*.yaml")
foreach(scenario IN LISTS link_scenarios)
  get_filename_component(name "${scenario}" NAME_WE)
  add_test(NAME link.${name}
           COMMAND heli-hil run "${scenario}" --quiet --out "${CMAKE_BINARY_DIR}/scenario_runs/link_${name}")
  set_tests_properties(link.${name} PROPERTIES LABELS scenario TIMEOUT 600 RUN_SERIAL TRUE
                       SKIP_REGULAR_EXPRESSION "only wall-clock criteria failed, and the host stole")
endforeach()

# The link's tests again, the fuzz among them, built with AddressSanitizer and UBSan (the
# link's and core's own sources compiled in, instrumented): hostile packets must not crash,
# overrun or leak, with the checks on (ctest runs both builds). Not in a sanitized build (the
# sanitize preset): there the link's own tests are these already.
string(FIND "${CMAKE_CXX_FLAGS}" "-fsanitize" sanitized)
if(sanitized EQUAL -1)
  file(GLOB link_sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/link/*.cpp")
  file(GLOB link_test_sources CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/tests/link/*_test.cpp")
  add_executable(heli_link_tests_sanitized ${link_sources} ${link_test_sources}
                 "${CMAKE_SOURCE_DIR}/core/rng.cpp" "${CMAKE_SOURCE_DIR}/core/config.cpp")
  set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(heli_link_tests_sanitized PRIVATE ${sanitize} -O1)
  target_link_options(heli_link_tests_sanitized PRIVATE ${sanitize})
  target_link_libraries(heli_link_tests_sanitized PRIVATE Eigen3::Eigen yaml-cpp ZLIB::ZLIB GTest::gtest_main)
  heli_sees(heli_link_tests_sanitized core link)
  heli_warnings(heli_link_tests_sanitized)
  gtest_discover_tests(heli_link_tests_sanitized TEST_PREFIX "sanitized." DISCOVERY_TIMEOUT 120
                       WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}" PROPERTIES LABELS unit)
endif()

# The install: `cmake --install` into a prefix, the prefix moved, the installed hover run from
# another working directory (the programs find their data from their own place).
set(check_paths ON)
if(sanitized GREATER -1)
  set(check_paths OFF)  # the sanitizers' reports name the sources: strings the programs hold
endif()
add_test(NAME install.prefix_moved_and_run
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -DWORK=${CMAKE_BINARY_DIR}/install_test -DCHECK_PATHS=${check_paths}
                 -P ${CMAKE_SOURCE_DIR}/cmake/InstalledRun.cmake)
set_tests_properties(install.prefix_moved_and_run PROPERTIES LABELS unit TIMEOUT 300
                     ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1")

# The loaders' fuzzer (tests/fuzz/loader_fuzz.cpp): 10^5 inputs with every test run, 10^6 in
# the long tier (label `long`: ./hil.sh test -L long). Not in a sanitized build, whose tier runs
# the unit tests alone (label `unit`): it would be built for nothing.
if(sanitized EQUAL -1)
add_executable(heli-fuzz "${CMAKE_SOURCE_DIR}/tests/fuzz/loader_fuzz.cpp")
target_link_libraries(heli-fuzz PRIVATE heli_campaign CLI11::CLI11)
heli_sees(heli-fuzz core world sim scenes vision control link onboard hil report campaign)
heli_warnings(heli-fuzz)
target_compile_definitions(heli-fuzz PRIVATE HELI_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME fuzz.loaders COMMAND heli-fuzz --inputs 100000 --seed 1 --work ${CMAKE_BINARY_DIR}/fuzz/loaders)
# Started first (a high cost): it runs alone on a core for minutes beside the rest.
set_tests_properties(fuzz.loaders PROPERTIES LABELS fuzz TIMEOUT 1800 COST 10000)
add_test(NAME fuzz.loaders_long COMMAND heli-fuzz --inputs 1000000 --seed 2 --work ${CMAKE_BINARY_DIR}/fuzz/loaders_long)
set_tests_properties(fuzz.loaders_long PROPERTIES LABELS long TIMEOUT 36000)
endif()

# An on-board computer written from docs/protocol.md alone (examples/python_onboard/): Python,
# attitude, heading and height hold, flown in lockstep over a link that loses 10 % of its
# datagrams, nothing refused either way.
add_test(NAME example.python_onboard
         COMMAND heli-hil run "${CMAKE_SOURCE_DIR}/examples/python_onboard/hover.yaml" --quiet
                 --onboard-program "${CMAKE_SOURCE_DIR}/examples/python_onboard/onboard.py"
                 --out "${CMAKE_BINARY_DIR}/scenario_runs/example_python_onboard")
set_tests_properties(example.python_onboard PROPERTIES LABELS scenario TIMEOUT 300 FIXTURES_SETUP python_onboard_run)
# Its estimates are all lost (it has no vision): judged by the hover's criteria, its estimate
# criterion fails as not measured (an estimate never offered as usable is never scored).
add_test(NAME example.python_onboard_fails_the_hovers_estimate_criterion
         COMMAND heli-hil check "${CMAKE_BINARY_DIR}/scenario_runs/example_python_onboard"
                 --criteria "${CMAKE_SOURCE_DIR}/scenarios/hover.yaml")
set_tests_properties(example.python_onboard_fails_the_hovers_estimate_criterion PROPERTIES LABELS scenario
                     FIXTURES_REQUIRED python_onboard_run
                     PASS_REGULAR_EXPRESSION "FAIL horizontal_estimate_error_rms_m +not measured")

# Every heli-hil command of the README and the guide (docs/*.md), run as written, a short
# flight where it flies (tests/docs/run_doc_commands.py): a page cannot say what the program no
# longer does.
file(GLOB_RECURSE doc_pages CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/docs/*.md")
foreach(page IN ITEMS "${CMAKE_SOURCE_DIR}/README.md" ${doc_pages})
  file(RELATIVE_PATH relative "${CMAKE_SOURCE_DIR}" "${page}")
  string(REGEX REPLACE "^docs/|\\.md$" "" name "${relative}")
  string(REPLACE "/" "." name "${name}")
  add_test(NAME docs.commands.${name}
           COMMAND "${CMAKE_SOURCE_DIR}/tests/docs/run_doc_commands.py" --source "${CMAKE_SOURCE_DIR}"
                   --build "${CMAKE_BINARY_DIR}" --work "${CMAKE_BINARY_DIR}/doc_commands/${name}" "${relative}")
  set_tests_properties(docs.commands.${name} PROPERTIES LABELS docs TIMEOUT 900)
endforeach()
