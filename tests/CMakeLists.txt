find_package(GTest REQUIRED)
include(GoogleTest)

# Every *_test.cpp below tests/ goes into one executable; ctest lists each TEST separately.
file(GLOB_RECURSE GRIDSPH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT GRIDSPH_VIEW)  # tests/view/ tests the view library (the window itself: cli/test_view.py)
  list(FILTER GRIDSPH_TEST_SOURCES EXCLUDE REGEX "/view/[^/]*_test\\.cpp$")
endif()
add_executable(gridsph_tests ${GRIDSPH_TEST_SOURCES})
target_link_libraries(gridsph_tests PRIVATE gridsph_lib GTest::gtest_main)
if(GRIDSPH_VIEW)
  target_link_libraries(gridsph_tests PRIVATE gridsph_view)
endif()
target_include_directories(gridsph_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gridsph_tests PRIVATE
  GRIDSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRIDSPH_BINARY="$<TARGET_FILE:gridsph>")
add_dependencies(gridsph_tests gridsph)
gtest_discover_tests(gridsph_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# Python tests (tests/**/test_*.py) run with Debian's python3, which has python3-vtk9 and
# matplotlib; each gets the program's path in GRIDSPH_BIN.
file(GLOB_RECURSE GRIDSPH_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(py ${GRIDSPH_PY_TESTS})
  get_filename_component(name ${py} NAME_WE)
  add_test(NAME py.${name} COMMAND /usr/bin/python3 ${py})
  set_tests_properties(py.${name} PROPERTIES TIMEOUT 900
    ENVIRONMENT "GRIDSPH_BIN=$<TARGET_FILE:gridsph>;GRIDSPH_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
