#pragma once
// Everything in atmolut::reference, the truth the LUTs are measured against: converged
// double-precision quadrature (reference.h), the Monte Carlo of all orders (monte_carlo.h), the
// direct methods seed and raymarch (methods.h), the accuracy ray sets and error measures
// (accuracy.h) and the search of table sizes for an error budget (size_search.h).
#include "atmolut/accuracy.h"
#include "atmolut/methods.h"
#include "atmolut/monte_carlo.h"
#include "atmolut/reference.h"
#include "atmolut/size_search.h"
