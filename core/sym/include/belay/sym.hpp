// belay/sym.hpp — everything of core/sym: expressions, sparsity, compiled Functions.
#pragma once

#include "belay/sym/expr.hpp"
#include "belay/sym/function.hpp"
#include "belay/sym/sparsity.hpp"
