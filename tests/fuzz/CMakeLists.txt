# libFuzzer targets of the readers (tools/fuzz.sh builds and runs them): configured only with
# -DFICTIO_FUZZ=ON and clang, where every target of the build is instrumented for coverage and
# built with AddressSanitizer and UndefinedBehaviorSanitizer (CMakeLists.txt).
add_executable(fuzz_scene fuzz_scene.cpp)
target_link_libraries(fuzz_scene PRIVATE fictio_coupled_io)
target_link_options(fuzz_scene PRIVATE -fsanitize=fuzzer)
add_executable(fuzz_bed_file fuzz_bed_file.cpp)
target_link_libraries(fuzz_bed_file PRIVATE fictio_dem_io)
target_link_options(fuzz_bed_file PRIVATE -fsanitize=fuzzer)
add_executable(fuzz_checkpoint fuzz_checkpoint.cpp)
target_link_libraries(fuzz_checkpoint PRIVATE fictio_coupled_io)
target_link_options(fuzz_checkpoint PRIVATE -fsanitize=fuzzer)
