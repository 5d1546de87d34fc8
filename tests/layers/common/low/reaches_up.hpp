#pragma once
// A low layer that includes a higher one: check_layers.cmake must refuse it.
#include "common/high/above.hpp"
