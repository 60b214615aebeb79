// The input limits of SPEC §2 are part of the public API (facet::Limits in facet/facet.h); every
// loader checks them before it allocates, so an over-limit file is an InputError, not an OOM kill.
#pragma once

#include "facet/facet.h"
