#include "safetwist/geometry/distance.hpp"

// Placeholder: the implementation lands with the geometry tests.
namespace safetwist::geometry {}
