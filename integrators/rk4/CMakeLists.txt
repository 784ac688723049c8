# Plugin "rk4" (kind "integrator"): classic fourth-order Runge-Kutta with `substeps`.
belay_add_plugin(belay_plugin_rk4 SOURCES plugin.cpp LIBS belay::integrators)
