# One executable per process or tool; each is a thin layer over the modules.
