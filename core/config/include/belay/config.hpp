// belay::config — YAML configs with typed, validated options and precise error locations.
#pragma once

#include "belay/config/error.hpp"
#include "belay/config/json.hpp"
#include "belay/config/load.hpp"
#include "belay/config/node.hpp"
#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"
#include "belay/config/suggest.hpp"
