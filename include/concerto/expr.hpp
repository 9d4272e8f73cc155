// The whole expression core in one include: leaves, operations and the evaluation context.
#pragma once

#include "concerto/expr/arithmetic.hpp"
#include "concerto/expr/columns.hpp"
#include "concerto/expr/constant.hpp"
#include "concerto/expr/eval_context.hpp"
#include "concerto/expr/expression.hpp"
#include "concerto/expr/frame_ops.hpp"
#include "concerto/expr/kinds.hpp"
#include "concerto/expr/result.hpp"
#include "concerto/expr/robot_frames.hpp"
#include "concerto/expr/rotation_ops.hpp"
#include "concerto/expr/scalar_functions.hpp"
#include "concerto/expr/signals.hpp"
#include "concerto/expr/variable_space.hpp"
#include "concerto/expr/variables.hpp"
#include "concerto/expr/vector_ops.hpp"
