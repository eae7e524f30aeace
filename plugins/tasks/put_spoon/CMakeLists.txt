gambench_add_plugin(put_spoon SOURCES put_spoon_task.cpp LINK gambench_sim)
