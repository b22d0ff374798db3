odamot_add_module(process)
