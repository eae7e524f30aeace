# The tabletop task family: a reader for task files and the generic WidowX task they
# describe (a library the tests link too), and the plugin that registers every file.
find_package(tomlplusplus REQUIRED)

add_library(gambench_tabletop STATIC
  src/expert.cpp
  src/expert_reader.cpp
  src/goal.cpp
  src/goal_reader.cpp
  src/layout_reader.cpp
  src/mode_reader.cpp
  src/mode_tracker.cpp
  src/object_reader.cpp
  src/placement_check.cpp
  src/table_reader.cpp
  src/tabletop_task.cpp
  src/task_file.cpp)
set_target_properties(gambench_tabletop PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(gambench_tabletop PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                             PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_link_libraries(gambench_tabletop PUBLIC gambench_sim PRIVATE tomlplusplus::tomlplusplus)
gambench_set_warnings(gambench_tabletop)

# Task files: installed under share/gambench/tasks, found relative to the plugin (in
# the build tree, through the build folder's link to the source tree).
set(GAMBENCH_TASK_INSTALL_DIR "${CMAKE_INSTALL_DATADIR}/gambench/tasks" CACHE INTERNAL "")
file(RELATIVE_PATH installed_task_dir "/prefix/${GAMBENCH_PLUGIN_INSTALL_DIR}" "/prefix/${GAMBENCH_TASK_INSTALL_DIR}")
gambench_add_plugin(tabletop SOURCES tabletop_plugin.cpp LINK gambench_tabletop)
target_compile_definitions(tabletop PRIVATE "GAMBENCH_INSTALLED_TASK_DIR=\"${installed_task_dir}\"")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/plugins/tasks/" DESTINATION "${GAMBENCH_TASK_INSTALL_DIR}"
        FILES_MATCHING PATTERN "*.toml")
