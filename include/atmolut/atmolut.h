#pragma once
// Everything in the core library, atmolut::atmolut (no graphics API, no file I/O): include this,
// or the headers of the concepts you use. The references live in atmolut::reference
// (atmolut/references.h), the files in atmolut::exr (atmolut/exr.h).
#include "atmolut/atmosphere.h"
#include "atmolut/bake.h"
#include "atmolut/error.h"
#include "atmolut/geometry.h"
#include "atmolut/lut_set.h"
#include "atmolut/optical_depth_lut.h"
#include "atmolut/parametrization.h"
#include "atmolut/params.h"
#include "atmolut/physics.h"
#include "atmolut/scattering_lut.h"
#include "atmolut/views.h"
