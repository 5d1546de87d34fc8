#pragma once
#include "common/low/reaches_up.hpp"
