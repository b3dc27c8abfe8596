#pragma once
// A bounded parallel loop for the bakers (internal header). Items are independent and each is
// written by exactly one thread, so the result does not depend on the thread count.
#include <string_view>

#include "atmolut/bake.h"

namespace atmolut::detail {

int resolve_thread_count(int requested);

// Runs body(i) for i in [0, count) on `options.threads` threads. Progress is reported from the
// calling thread only; a false from the callback stops the loop and throws Cancelled.
template <class Body>
void parallel_for(int count, const BakeOptions& options, std::string_view stage, Body&& body);

}  // namespace atmolut::detail

#include "parallel_impl.h"
