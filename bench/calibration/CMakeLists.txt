# The stand fit's figures over simulated stand runs with known truth (a plain
# program printing measured values beside the issue's targets; exit 1 if one is missed).
add_executable(stand_fit_figures stand_fit_figures.cpp)
target_link_libraries(stand_fit_figures PRIVATE mwd::core)
