# tests: one doctest executable; TEST_SUITE names become CTest labels (unit, physics, slow, ...).
include(doctest)
add_executable(dem_tests
  test_main.cpp
  test_binary_collision.cpp
  test_conservation.cpp
  test_contact_history.cpp
  test_neighbor_list.cpp)
target_link_libraries(dem_tests PRIVATE dem2d_drivers doctest::doctest)
target_include_directories(dem_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
doctest_discover_tests(dem_tests ADD_LABELS 1)
