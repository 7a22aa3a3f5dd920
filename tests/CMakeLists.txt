find_package(GTest REQUIRED)
include(GoogleTest)

# Unit and physics tests: one binary, every tests/*_test.cpp file.
file(GLOB MENISCUS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(meniscus_tests ${MENISCUS_TEST_SOURCES})
target_compile_options(meniscus_tests PRIVATE -Wall -Wextra)
target_link_libraries(meniscus_tests PRIVATE meniscus_lib GTest::gtest GTest::gtest_main
  tomlplusplus::tomlplusplus)
# Tests that drive the command line find the program and the case files here.
target_compile_definitions(meniscus_tests PRIVATE
  MENISCUS_EXE="$<TARGET_FILE:meniscus>"
  MENISCUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(meniscus_tests meniscus)
# ctest runs tests side by side and each uses every core through OpenMP: threads that spin while
# waiting at barriers would then steal the cores the others need (10x slower measured), so the
# tests wait passively.
gtest_discover_tests(meniscus_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS "unit" ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

# The paper's reduced targets that the code does not meet yet, and long validation runs: their
# own binary, label "validation", left out of the default suite (scripts/test.sh).
file(GLOB MENISCUS_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/validation/*_test.cpp)
add_executable(meniscus_validation_tests ${MENISCUS_VALIDATION_SOURCES})
target_compile_options(meniscus_validation_tests PRIVATE -Wall -Wextra)
target_link_libraries(meniscus_validation_tests PRIVATE meniscus_lib GTest::gtest GTest::gtest_main)
target_compile_definitions(meniscus_validation_tests PRIVATE MENISCUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(meniscus_validation_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS "validation" ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
