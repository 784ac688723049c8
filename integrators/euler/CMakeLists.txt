# Plugin "euler" (kind "integrator"): explicit Euler with `substeps`.
belay_add_plugin(belay_plugin_euler SOURCES plugin.cpp LIBS belay::integrators)
