// A multibody source including its own and the spatial layer's headers: compiles.
#include "multibody/elements.hpp"
#include "postcapture/multibody/model.hpp"
#include "spatial/cholesky.hpp"
