# The Meniscus library: everything but the command line.
file(GLOB_RECURSE MENISCUS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/meniscus/*.cpp)
configure_file(meniscus/core/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/meniscus/core/version.hpp @ONLY)

add_library(meniscus_lib STATIC ${MENISCUS_SOURCES})
target_include_directories(meniscus_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_features(meniscus_lib PUBLIC cxx_std_20)
target_compile_options(meniscus_lib PRIVATE -Wall -Wextra)
if(MENISCUS_NATIVE)
  target_compile_options(meniscus_lib PUBLIC -march=native)
endif()
target_compile_definitions(meniscus_lib PUBLIC $<$<CONFIG:Release>:EIGEN_NO_DEBUG>)
target_link_libraries(meniscus_lib PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE tomlplusplus::tomlplusplus PkgConfig::CAIRO)
