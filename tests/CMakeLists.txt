find_package(GTest REQUIRED)
file(GLOB DPPO_TEST_SOURCES CONFIGURE_DEPENDS *_test.cc)
if(NOT DPPO_WITH_VIZ)
  list(FILTER DPPO_TEST_SOURCES EXCLUDE REGEX "viz_test.cc")
endif()
add_executable(dppo_tests ${DPPO_TEST_SOURCES} support/test_main.cc)
target_link_libraries(dppo_tests PRIVATE dppo GTest::gtest)
if(DPPO_WITH_VIZ)
  target_link_libraries(dppo_tests PRIVATE dppo_viz)
  target_compile_definitions(dppo_tests PRIVATE DPPO_WITH_VIZ)
endif()
target_precompile_headers(dppo_tests REUSE_FROM dppo)
target_compile_definitions(dppo_tests PRIVATE DPPO_CLI="$<TARGET_FILE:dppo_cli>"
                                              DPPO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                              DPPO_BINARY_DIR="${PROJECT_BINARY_DIR}")
add_dependencies(dppo_tests dppo_cli)
include(GoogleTest)
gtest_discover_tests(dppo_tests DISCOVERY_TIMEOUT 60)

# dppo used from another CMake project: installed and found with find_package, and embedded with
# add_subdirectory (configured only: building it would compile dppo a second time)
add_test(NAME Embedding.FindPackageConsumerBuildsAndRuns
         COMMAND ${CMAKE_COMMAND} -DDPPO_BINARY_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_find_package
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/find_package_test.cmake)
add_test(NAME Embedding.AddSubdirectoryConsumerConfigures
         COMMAND ${CMAKE_COMMAND} --fresh -S ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -B ${CMAKE_CURRENT_BINARY_DIR}/consumer_add_subdirectory
                 -DDPPO_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DDPPO_WITH_VIZ=OFF)
set_tests_properties(Embedding.FindPackageConsumerBuildsAndRuns
                     Embedding.AddSubdirectoryConsumerConfigures PROPERTIES TIMEOUT 600)

# the rooms of src/dppo/ include each other without a cycle (docs/design.md)
add_test(NAME Design.RoomsIncludeEachOtherWithoutACycle
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_rooms.py ${PROJECT_SOURCE_DIR})

# the report page in a real browser (headless Chromium): every figure loads, the page is not blank
add_test(NAME Report.PageLoadsInHeadlessChromium
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_report_page.py ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/check_report_page)
set_tests_properties(Report.PageLoadsInHeadlessChromium PROPERTIES TIMEOUT 300)

# results/report/'s figures are what experiments/report.sh draws from the kept results
add_test(NAME Report.KeptFiguresAreReproducedByteForByte
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_report_figures.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/check_report_figures)
set_tests_properties(Report.KeptFiguresAreReproducedByteForByte PROPERTIES TIMEOUT 600)

# the loaders under libFuzzer with AddressSanitizer and UndefinedBehaviorSanitizer (a short run;
# fuzz/run.sh with its default runs a million inputs per loader)
add_test(NAME Fuzz.LoadersUnderAsanAndUbsan
         COMMAND ${PROJECT_SOURCE_DIR}/fuzz/run.sh $<TARGET_FILE:dppo_cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/fuzz 20000)
set_tests_properties(Fuzz.LoadersUnderAsanAndUbsan PROPERTIES TIMEOUT 600)
