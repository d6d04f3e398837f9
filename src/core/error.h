// The two kinds of failure the command reports, bad input (exit 2) and a failed render (exit 1):
// the library's public types (include/senca/error.h), which senca's own code throws.
#pragma once

#include "senca/error.h"
