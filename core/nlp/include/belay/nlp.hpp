// belay::nlp — the NLP as a solver sees it, the solver interface and helpers for both sides.
#pragma once

#include "belay/nlp/derivative_check.hpp"
#include "belay/nlp/problem.hpp"
#include "belay/nlp/solver.hpp"
#include "belay/nlp/staged.hpp"
#include "belay/nlp/structure.hpp"
#include "belay/nlp/timed_problem.hpp"
#include "belay/nlp/violation.hpp"
