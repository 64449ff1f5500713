#pragma once
// Moved (issue 10): the image types are model/image.h, reading and writing io/image_io.h. This
// forwarding header stays only until the last includers (files other engineers are editing right
// now) switch; include the two headers above instead.

#include "io/image_io.h"
#include "model/image.h"
