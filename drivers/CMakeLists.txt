# drivers: the dem2d program's commands (run, resume, verify, analyze, and the command line that
# dispatches them with sweep, profile, kernels, exit-codes) over the libraries of the folders beside it.
add_library(dem2d_drivers STATIC
  run_command.cpp
  analyze_command.cpp
  analysis_files.cpp
  verify_command.cpp)
target_include_directories(dem2d_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR} ${DEM2D_GENERATED_DIR})
add_dependencies(dem2d_drivers dem2d_version)
target_link_libraries(dem2d_drivers PUBLIC dem2d_run dem2d_campaign dem2d_profile dem2d_scenes dem2d_io dem2d_engine
                      dem2d_analysis tomlplusplus::tomlplusplus fmt::fmt OpenMP::OpenMP_CXX)

add_executable(dem2d main.cpp)
target_link_libraries(dem2d PRIVATE dem2d_drivers CLI11::CLI11)
# `cmake --install build/release --prefix DIR`: a copy of the program that rebuilds never touch
# (long campaigns run from one)
install(TARGETS dem2d RUNTIME DESTINATION bin)
# the Python package (plots, readers, figures) where the installed program finds it, and a link to it
# in the build tree for the program built there (io/python_plots.hpp)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/python/dem2d DESTINATION share/dem2d/python PATTERN "__pycache__" EXCLUDE)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/python ${CMAKE_BINARY_DIR}/python SYMBOLIC)
