#pragma once
// Everything in the core library (no graphics API, no file I/O): include this, or the headers
// of the concepts you use.
#include "atmolut/bake.h"
#include "atmolut/error.h"
#include "atmolut/geometry.h"
#include "atmolut/lut_set.h"
#include "atmolut/methods.h"
#include "atmolut/accuracy.h"
#include "atmolut/optical_depth_lut.h"
#include "atmolut/parametrization.h"
#include "atmolut/params.h"
#include "atmolut/physics.h"
#include "atmolut/monte_carlo.h"
#include "atmolut/reference.h"
#include "atmolut/scattering_lut.h"
