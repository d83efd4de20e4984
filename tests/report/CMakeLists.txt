add_executable(test_report
  test_classify.cpp
  test_metrics.cpp
  test_html.cpp
)
target_link_libraries(test_report PRIVATE shadowlab_report shadowlab_truth GTest::gtest_main)
gtest_discover_tests(test_report DISCOVERY_TIMEOUT 60)

# The pages in a real browser, when Debian's chromium is installed
# (SHADOWLAB_BROWSER=1 tools/setup.sh installs it; CI leaves it out).
find_program(SHADOWLAB_CHROMIUM NAMES chromium chromium-browser)
if(SHADOWLAB_CHROMIUM)
  add_test(NAME report_in_browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:shadowlab>
                   ${PROJECT_SOURCE_DIR}/tools/check_report.sh)
  set_tests_properties(report_in_browser PROPERTIES TIMEOUT 300)
else()
  message(STATUS "chromium not found: the report_in_browser test is left out")
endif()
