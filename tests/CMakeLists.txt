add_executable(fictio_tests
  test_main.cpp
  test_fractions.cpp
  test_drag.cpp
  test_gas.cpp
  test_scene.cpp
)
target_link_libraries(fictio_tests PRIVATE fictio_io doctest::doctest)
target_compile_definitions(fictio_tests PRIVATE FICTIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
