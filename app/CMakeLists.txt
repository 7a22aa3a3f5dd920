file(GLOB MENISCUS_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(meniscus ${MENISCUS_APP_SOURCES})
target_compile_options(meniscus PRIVATE -Wall -Wextra)
target_link_libraries(meniscus PRIVATE meniscus_lib CLI11::CLI11 tomlplusplus::tomlplusplus)
