# libFuzzer targets (MENISCUS_FUZZ=ON, clang; the top level instruments every target for
# coverage, ASan and UBSan). scripts/fuzz.sh builds and runs them.
foreach(name case_fuzzer checkpoint_fuzzer)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE meniscus_lib)
endforeach()
