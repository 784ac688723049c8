// belay::plugin — run-time plugins (Boost.DLL): the exported record and the registry.
#pragma once

#include "belay/plugin/plugin.hpp"
#include "belay/plugin/registry.hpp"
