gambench_add_plugin(put_carrot SOURCES put_carrot_task.cpp LINK gambench_sim)
