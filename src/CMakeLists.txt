# The Meniscus library: everything but the command line.
file(GLOB_RECURSE MENISCUS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/meniscus/*.cpp)
configure_file(meniscus/core/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/meniscus/core/version.hpp @ONLY)
# The built-in default case is cases/square_drop_2d.toml itself, embedded as a string; editing
# the case file re-runs the configure step.
set(MENISCUS_DEFAULT_CASE_FILE ${PROJECT_SOURCE_DIR}/cases/square_drop_2d.toml)
file(READ ${MENISCUS_DEFAULT_CASE_FILE} MENISCUS_DEFAULT_CASE_TOML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MENISCUS_DEFAULT_CASE_FILE})
configure_file(meniscus/case/default_case.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/meniscus/case/default_case.hpp @ONLY)

# The git revision goes into every summary.json and VTU header (provenance), refreshed each build.
set(MENISCUS_REVISION_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/git_revision.cpp)
add_custom_target(meniscus_git_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${MENISCUS_REVISION_SOURCE}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${MENISCUS_REVISION_SOURCE}
  COMMENT "Recording the git revision")

add_library(meniscus_lib STATIC ${MENISCUS_SOURCES} ${MENISCUS_REVISION_SOURCE})
add_dependencies(meniscus_lib meniscus_git_revision)
target_include_directories(meniscus_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_features(meniscus_lib PUBLIC cxx_std_20)
target_compile_options(meniscus_lib PRIVATE -Wall -Wextra)
if(MENISCUS_NATIVE)
  target_compile_options(meniscus_lib PUBLIC -march=native)
endif()
target_compile_definitions(meniscus_lib PUBLIC $<$<CONFIG:Release>:EIGEN_NO_DEBUG>)
# zlib: the checksum of checkpoint files (io/checkpoint.hpp).
find_package(ZLIB REQUIRED)
target_link_libraries(meniscus_lib PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus PkgConfig::CAIRO ZLIB::ZLIB)
