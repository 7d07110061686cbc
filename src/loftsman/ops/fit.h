#pragma once
/// \file fit.h
/// Fitting, in two parts: simplification of NURBS and T-spline surfaces to a tolerance, the
/// top-down simplification of S04 (Sederberg, Cardon, Finnigan, North, Zheng, Lyche, "T-spline
/// simplification and local refinement", SIGGRAPH 2004, section 5; ops/simplify.h), and fitting
/// unordered points, a point cloud or a triangle mesh's vertices (ops/fit_points.h). Both share
/// their least squares, fairness and held sides (ops/fit_common.h, internal).

#include "loftsman/ops/fit_points.h"
#include "loftsman/ops/simplify.h"
