include(GoogleTest)
# cpp-httplib (Debian's libcpp-httplib-dev is a compiled library): the stand-in model server
# of the model backends' tests. pkg-config carries the feature defines its ABI was built with.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# Unit tests: every tests/unit/*.cpp is one binary's worth of cases.
file(GLOB TRAVEL_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(travel_unit_tests ${TRAVEL_UNIT_TESTS})
target_link_libraries(travel_unit_tests PRIVATE travel_common GTest::gtest_main PkgConfig::CPP_HTTPLIB ${OPENCV_imgcodecs_LIBRARY})
target_compile_definitions(travel_unit_tests PRIVATE
  TRAVEL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TRAVEL_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
# A TIMEOUT on each case: a hang fails the case instead of the whole run.
gtest_discover_tests(travel_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 120)

# Integration tests: real processes, real files, real sockets.
file(GLOB TRAVEL_INTEGRATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/integration/*.cpp)
if(TRAVEL_INTEGRATION_TESTS)
  add_executable(travel_integration_tests ${TRAVEL_INTEGRATION_TESTS})
  target_link_libraries(travel_integration_tests PRIVATE travel_common GTest::gtest_main PkgConfig::CPP_HTTPLIB
                        ${OPENCV_imgcodecs_LIBRARY})
  target_compile_definitions(travel_integration_tests PRIVATE
    TRAVEL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TRAVEL_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  gtest_discover_tests(travel_integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration TIMEOUT 300)
  # The tests spawn these from TRAVEL_BIN_DIR (travel-launch starts the services), so
  # `make travel_integration_tests` builds them too. Every services/<name> process counts.
  set(TRAVEL_SPAWNED travel travel-launch)
  file(GLOB TRAVEL_SPAWNED_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/services/*)
  foreach(dir ${TRAVEL_SPAWNED_DIRS})
    get_filename_component(name ${dir} NAME)
    string(REPLACE "_" "-" name ${name})  # services/echo_worker -> travel-echo-worker
    if(TARGET travel-${name})
      list(APPEND TRAVEL_SPAWNED travel-${name})
    endif()
  endforeach()
  add_dependencies(travel_integration_tests ${TRAVEL_SPAWNED})
endif()

# Command-line tests: the travel binary on real files, checked by an independent implementation.
foreach(script demo_end_to_end paper_scans bad_input report_chromium make_r4r fit_ranking)
  add_test(NAME cli.${script} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script}.sh $<TARGET_FILE:travel> ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.${script} PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 300)
endforeach()

# The README's results, pinned (tests/golden): rerun, independently checked, compared.
add_test(NAME cli.golden_results COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden.py --travel $<TARGET_FILE:travel>)
set_tests_properties(cli.golden_results PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 600)
# Without the data or a run: the README's results rows and BENCHMARKS.md's golden tables are
# those the golden files give (a hand edit of either fails).
add_test(NAME cli.golden_docs COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden.py --docs-only)
set_tests_properties(cli.golden_docs PROPERTIES LABELS cli TIMEOUT 30)

# Across hosts: network namespaces as hosts, CURVE over the veth addresses (root only; skips otherwise).
add_test(NAME cli.multi_host COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/multi_host.sh $<TARGET_FILE:travel> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.multi_host PROPERTIES LABELS cli SKIP_RETURN_CODE 77 TIMEOUT 300)
# deploy/ (systemd units, Kubernetes manifests): checked by parsing, no cluster or container engine.
add_test(NAME deploy.manifests COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/deploy/check_deploy.py ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(deploy.manifests PROPERTIES LABELS cli TIMEOUT 120)
# deploy/ run for real (podman, root): the images built, the compose and the play kube deployments
# given the paper's five scans with a grounding container killed mid-run, all taken down again.
# Minutes: `ctest -L containers` runs it alone, `ctest -LE containers` leaves it out. Skips where
# podman cannot run, and fails there under CI=true.
add_test(NAME deploy.containers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy/containers.sh $<TARGET_FILE:travel> ${CMAKE_SOURCE_DIR})
set_tests_properties(deploy.containers PROPERTIES LABELS "deploy;containers" SKIP_RETURN_CODE 77 TIMEOUT 1200 RUN_SERIAL TRUE)
# Headless Chromium is a dozen processes: alone, it does not starve the timing-sensitive tests.
set_tests_properties(cli.report_chromium PROPERTIES RUN_SERIAL TRUE)

# The layers of common/ (common/CMakeLists.txt): the real tree has no upward include, and the
# check names one planted in tests/layers.
add_test(NAME layers.no_upward_include
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR}/common -DLAYERS=${TRAVEL_LAYER_TABLE}
                 -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake)
add_test(NAME layers.an_upward_include_is_named
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layers/common -DLAYERS=@low=@high=low
                 -P ${CMAKE_SOURCE_DIR}/cmake/check_layers.cmake)
set_tests_properties(layers.an_upward_include_is_named PROPERTIES PASS_REGULAR_EXPRESSION
  "common/low/reaches_up.hpp: #include \"common/high/above.hpp\": layer 'low' does not depend on 'high'")
set_tests_properties(layers.no_upward_include layers.an_upward_include_is_named PROPERTIES LABELS unit TIMEOUT 60)
