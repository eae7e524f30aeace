// "Did you mean ...?" for misspelled names (the SDK's, so plugins suggest the same way).
#pragma once

#include <gambench/suggest.hpp>

namespace gambench::host {

using gambench::edit_distance;
using gambench::nearest;

}  // namespace gambench::host
